"""Text that UTF-8 cannot encode (a lone surrogate) is a parastiff error, not pyo3's
``UnicodeEncodeError`` (issue 24, E).

What broke: ``ps.Model.from_toml`` and ``ps.Model.preset`` given a string with a lone surrogate
(``"\\udc80"``, what ``os.fsdecode`` makes of an undecodable byte) raised ``UnicodeEncodeError``
from the argument conversion, outside the ``ParastiffError`` hierarchy.
"""

from __future__ import annotations

import pytest

import parastiff as ps

LONE = "\udc80"


@pytest.mark.parametrize(
    "text",
    [LONE, "# a comment " + LONE + "\n", ps.Model.preset("tripteron").to_toml() + "# " + LONE],
)
def test_from_toml_with_a_lone_surrogate_is_an_invalid_model(text):
    with pytest.raises(ps.InvalidModelError, match="lone surrogate") as e:
        ps.Model.from_toml(text)
    assert isinstance(e.value, ps.ParastiffError) and isinstance(e.value, ValueError)


def test_a_preset_name_with_a_lone_surrogate_is_an_invalid_model():
    with pytest.raises(ps.InvalidModelError, match="lone surrogate"):
        ps.Model.preset("tripteron" + LONE)


def test_text_without_one_still_reads():
    text = ps.Model.preset("tripteron").to_toml()
    assert ps.Model.from_toml(text) == ps.Model.from_toml(text + "# café\n")
