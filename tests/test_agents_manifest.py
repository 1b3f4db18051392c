"""The shipped agents' model files are checked by SHA-256 against the committed manifest before
they are loaded (loading one runs code); a changed file is refused."""

from __future__ import annotations

import hashlib
import shutil

import pytest

from agents import pretrained
from sensorless_push import cli


def test_the_manifest_lists_every_shipped_model_file_with_its_digest():
    listed = pretrained._digests(pretrained.MANIFEST)
    files = sorted(p.name for p in pretrained.PRETRAINED_DIR.glob("*.zip"))
    assert sorted(listed) == files
    for name in files:
        digest = hashlib.sha256((pretrained.PRETRAINED_DIR / name).read_bytes()).hexdigest()
        assert listed[name] == digest, name
        assert (
            pretrained.verify(pretrained.PRETRAINED_DIR / name) == pretrained.PRETRAINED_DIR / name
        )


def _changed_copy(tmp_path, name: str = "learned.zip"):
    """A copy of a shipped model and of the manifest in tmp_path, one byte of the model changed."""
    shutil.copy(pretrained.MANIFEST, tmp_path / pretrained.MANIFEST.name)
    copy = tmp_path / name
    shutil.copy(pretrained.PRETRAINED_DIR / name, copy)
    data = bytearray(copy.read_bytes())
    data[len(data) // 2] ^= 0x01
    copy.write_bytes(bytes(data))
    return copy


def test_a_changed_byte_is_refused_before_loading(tmp_path):
    copy = _changed_copy(tmp_path)
    with pytest.raises(pretrained.ModelFileChanged, match="learned.zip has SHA-256 .* refused"):
        pretrained.verify(copy)
    with pytest.raises(pretrained.ModelFileChanged):  # the policy is never built from it
        pretrained._loader(copy, shipped=True)(None)
    (tmp_path / "unlisted.zip").write_bytes(b"PK")
    with pytest.raises(pretrained.ModelFileChanged, match="not listed"):
        pretrained.verify(tmp_path / "unlisted.zip")


def test_evaluate_refuses_a_changed_shipped_agent_in_one_line(tmp_path, monkeypatch, capsys):
    copy = _changed_copy(tmp_path)
    monkeypatch.setattr(pretrained, "PRETRAINED_DIR", tmp_path)  # the shipped files, one changed
    assert cli.main(["evaluate", "--policy", "learned", "--episodes", "2"]) == 2
    out = capsys.readouterr()
    assert out.out == "" and out.err.count("\n") == 1 and f"{copy} has SHA-256" in out.err


def test_a_users_own_model_is_not_hashed(tmp_path):
    own = tmp_path / "model.zip"
    shutil.copy(pretrained.PRETRAINED_DIR / "learned.zip", own)
    own.write_bytes(own.read_bytes() + b"\0")  # not a shipped file: no manifest applies
    pretrained.check_model_file(str(own))  # no ModelFileChanged: loaded with the help's warning


def test_writing_the_manifest_lists_what_a_folder_ships(tmp_path):
    shutil.copy(pretrained.PRETRAINED_DIR / "learned.zip", tmp_path / "learned.zip")
    manifest = pretrained.write_manifest(tmp_path)
    assert manifest.read_text() == next(
        line + "\n"
        for line in pretrained.MANIFEST.read_text().splitlines()
        if "learned.zip" in line
    )
    assert pretrained.verify(tmp_path / "learned.zip") == tmp_path / "learned.zip"
