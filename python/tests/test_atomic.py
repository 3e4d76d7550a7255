"""The journal files of ``wheelrail.distributed`` are written by the library's atomic rule
(``wheelrail::output::write_atomic``), as the CLI writes its own: complete or absent, and a
path that is not a regular file is refused instead of replaced (issue 19: ``--out
/dev/stdout`` once became a CSV file)."""

import os

import pytest

from wheelrail import distributed


def test_a_unit_file_is_complete_and_leaves_no_temporary(tmp_path):
    path = tmp_path / "000001.json"
    distributed._write_atomic(path, '{"index": 1}')
    assert path.read_text() == '{"index": 1}'
    distributed._write_atomic(path, '{"index": 2}')
    assert path.read_text() == '{"index": 2}'
    assert sorted(p.name for p in tmp_path.iterdir()) == ["000001.json"]


def test_a_link_or_a_folder_is_refused_not_replaced(tmp_path):
    target = tmp_path / "target.json"
    target.write_text("kept")
    link = tmp_path / "link.json"
    os.symlink(target, link)
    with pytest.raises(OSError, match="it is a symbolic link, not a regular file"):
        distributed._write_atomic(link, "{}")
    assert link.is_symlink() and target.read_text() == "kept"
    folder = tmp_path / "folder.json"
    folder.mkdir()
    with pytest.raises(OSError, match="it is a folder"):
        distributed._write_atomic(folder, "{}")
