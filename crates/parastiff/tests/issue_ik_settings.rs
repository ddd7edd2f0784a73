//! Regression: `Model::from_parts` accepted any `IkSettings`. Only a model *file* had its
//! `[ik]` tolerances range-checked, so a hand-built model with `tolerance = NaN` made every
//! acceptance test of the IK compare false and returned unconverged joints as `Ok`, and a
//! NaN `singularity_tolerance` disabled `Error::Singular`. Now both are checked when the
//! model is built, whatever builds it.

use parastiff::{Error, IkSettings, Model, Tripteron};

fn rebuilt(ik: IkSettings) -> parastiff::Result<Model> {
    let model = Tripteron::default().to_model();
    Model::from_parts(None, model.legs().to_vec(), model.workspace().copied(), ik)
}

#[test]
fn non_finite_or_out_of_range_tolerances_are_refused_when_the_model_is_built() {
    let ok = IkSettings::default();
    assert!(rebuilt(ok).is_ok());
    for tolerance in [f64::NAN, f64::INFINITY, 0.0, -1e-12, 1.0] {
        let e = rebuilt(IkSettings { tolerance, ..ok }).unwrap_err();
        assert!(
            matches!(&e, Error::InvalidModel { reason, .. } if reason.contains("ik.tolerance")),
            "tolerance {tolerance}: {e}"
        );
    }
    for singularity_tolerance in [f64::NAN, f64::INFINITY, -1e-9, 1.0] {
        let e = rebuilt(IkSettings {
            singularity_tolerance,
            ..ok
        })
        .unwrap_err();
        assert!(
            matches!(&e, Error::InvalidModel { reason, .. } if reason.contains("singularity_tolerance")),
            "singularity_tolerance {singularity_tolerance}: {e}"
        );
    }
    // The boundary values the file format accepts are accepted here too.
    assert!(
        rebuilt(IkSettings {
            singularity_tolerance: 0.0,
            ..ok
        })
        .is_ok()
    );
}
