"""CLI messages on common mistakes: a folder, a generator spec, a polygon mesh, a bad seed."""

from __future__ import annotations

import json

import pytest

from mesh_duality.app.cli import main

READABLE = [".ply", ".obj", ".stl", ".off", ".npz", ".vtk", ".vtp"]


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_info_on_a_folder_says_so_and_lists_every_readable_suffix(capsys, tmp_path):
    code, out, err = run(capsys, "info", str(tmp_path))
    assert code == 3 and out == ""
    (line,) = err.splitlines()
    assert line.startswith("error: ") and "is a folder, not a mesh file" in line
    assert all(suffix in line for suffix in READABLE)


@pytest.mark.parametrize(
    ("spec", "vertices", "faces"), [("icosphere:2", 162, 320), ("icosahedron", 12, 20)]
)
def test_info_takes_a_generator_spec_like_claims(capsys, spec, vertices, faces):
    code, out, _ = run(capsys, "info", spec, "--json")
    assert code == 0
    report = json.loads(out)
    assert (report["n_vertices"], report["n_faces"]) == (vertices, faces)


def test_reconstruct_takes_a_generator_spec(capsys):
    code, out, _ = run(capsys, "reconstruct", "icosphere:1", "--json")
    report = json.loads(out)
    # icosphere:1 has no odd-odd edge but kernel 0: least squares recovers it to round-off
    assert code == 0 and report["reconstructed"] and report["kernel_dim"] == 0
    assert report["max_error"] < 1e-12


def test_a_polygon_mesh_is_refused_with_a_pointer_to_repair(capsys, tmp_path):
    path = tmp_path / "quad.off"
    path.write_text("OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n")
    code, _, err = run(capsys, "info", str(path))
    assert code == 3
    (line,) = err.splitlines()
    assert "is not a triangle (size 4)" in line and f"mesh-duality repair {path}" in line
    assert "core.io" not in line  # library advice is for library users, not the command's


def test_extra_arguments_show_the_commands_own_usage(capsys):
    """``info a b``: info's usage line and the extra argument named, not the top-level
    usage of every command."""
    with pytest.raises(SystemExit) as exit_info:
        main(["info", "icosphere:1", "icosphere:2"])
    err = capsys.readouterr().err
    assert exit_info.value.code == 2
    assert err.splitlines()[0].startswith("usage: mesh-duality info ")
    assert err.splitlines()[-1] == "mesh-duality info: error: unrecognized arguments: icosphere:2"


def test_a_seed_edge_vertex_out_of_range_is_named(capsys):
    code, out, err = run(capsys, "reconstruct", "icosphere:1", "--seed-edge", "0", "99999")
    assert code == 3 and out == ""
    assert err.strip() == (
        "error: --seed-edge: vertex 99999 is out of range (the mesh has vertices 0..41)"
    )


def test_every_option_of_every_command_says_what_it_does_in_plain_text():
    import argparse

    from mesh_duality.app.cli import build_parser

    parser = build_parser()
    (commands,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    assert len(commands.choices) >= 10
    for name, sub in commands.choices.items():
        silent = [
            a.option_strings[-1]
            for a in sub._actions
            if a.option_strings and a.help in (None, "") and a.help is not argparse.SUPPRESS
        ]
        assert not silent, (name, silent)
        text = sub.format_help()
        assert "``" not in text, name  # reStructuredText quotes of a docstring
