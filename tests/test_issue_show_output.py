"""``parastiff show --out``: the file it names is the file it writes, and writing it is atomic
(issue 24, D2 and D3).

What broke: ``--out PATH`` without an extension wrote ``PATH.png`` (matplotlib's default) and
reported ``wrote PATH``; ``--out /dev/full`` exited 0 after creating ``/dev/full.png``; and a
failed write (a full disk) replaced a good image with a truncated one.
"""

from __future__ import annotations

import numpy as np
import pytest

from parastiff import cli
from parastiff._output import write_file_atomic

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def _show(capsys, *out: str) -> tuple[int, str]:
    try:
        code = cli.main(["show", "--at", "0.5,0.5,0.5", *out])
    except SystemExit as e:  # argparse refuses an option with exit code 2
        code = int(e.code or 0)
    return code, capsys.readouterr().err


@pytest.mark.parametrize("name", ["robot", "robot.", "robot.txt", "full"])
def test_an_out_path_without_an_image_extension_is_refused(tmp_path, capsys, name):
    code, err = _show(capsys, "--out", str(tmp_path / name))
    assert code == 2
    assert "--out" in err and ".png" in err and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []  # nothing written, under any name


def test_an_out_path_that_is_a_folder_is_refused(tmp_path, capsys):
    folder = tmp_path / "pictures.png"
    folder.mkdir()
    code, err = _show(capsys, "--out", str(folder))
    assert code == 2 and "folder" in err
    assert list(folder.iterdir()) == []


@pytest.mark.parametrize("suffix", [".png", ".svg", ".pdf"])
def test_the_file_written_is_the_file_named(tmp_path, capsys, suffix):
    out = tmp_path / f"robot{suffix}"
    code, err = _show(capsys, "--out", str(out))
    assert code == 0, err
    assert err.strip().splitlines()[-1] == f"wrote {out}"
    assert [p.name for p in tmp_path.iterdir()] == [out.name]  # no temporary left beside it
    head = out.read_bytes()[:8]
    expected = {".png": PNG_SIGNATURE[:4], ".svg": b"<?xml", ".pdf": b"%PDF"}[suffix]
    assert head.startswith(expected)


def test_a_failed_write_leaves_the_earlier_file_and_no_temporary(tmp_path):
    final = tmp_path / "robot.png"
    final.write_bytes(b"the good image")

    def fails_half_way(tmp):
        tmp.write_bytes(b"trunc")  # part of the new image, then the disk is full
        raise OSError(28, "No space left on device")

    with pytest.raises(OSError, match="No space left"):
        write_file_atomic(final, fails_half_way)
    assert final.read_bytes() == b"the good image"
    assert [p.name for p in tmp_path.iterdir()] == ["robot.png"]


def test_an_interrupted_write_leaves_the_earlier_file(tmp_path):
    final = tmp_path / "robot.png"
    final.write_bytes(b"the good image")

    def interrupted(tmp):
        tmp.write_bytes(np.arange(10, dtype=np.uint8).tobytes())
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        write_file_atomic(final, interrupted)
    assert final.read_bytes() == b"the good image"
    assert [p.name for p in tmp_path.iterdir()] == ["robot.png"]
