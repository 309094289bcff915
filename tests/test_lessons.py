"""Lesson files: the built-in lesson is complete and consistent; broken files are reported
with their file, line, step and key."""

from __future__ import annotations

import textwrap

import pytest

from mesh_duality.app.lessons import LESSONS_DIR, builtin_lessons
from mesh_duality.app.lessons.loader import (
    CAMERA_PRESETS,
    TABS,
    LessonError,
    equation_problem,
    load_lesson,
    parse_lesson,
    resolve_mesh,
)
from mesh_duality.app.loading import load_mesh
from mesh_duality.core.errors import MeshError
from mesh_duality.core.generators import mesh_from_spec, octahedron
from mesh_duality.core.io import write_mesh

GOOD_STEP = """
[[step]]
title = "A step"
mesh = "icosahedron"
tab = "mesh"
text = "Two sentences. Of text."
equation = "χ = 2"
"""


def write(tmp_path, text, name="lesson.toml"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text).lstrip("\n"), encoding="utf-8")
    return path


def lesson_text(*steps, header='title = "T"\n'):
    return header + "".join(steps)


# ------------------------------------------------------------------------ built-in lessons
def test_there_is_a_builtin_lesson_covering_every_part_of_the_paper():
    paths = builtin_lessons()
    assert paths and all(p.parent == LESSONS_DIR for p in paths)
    steps = [s for p in paths for s in load_lesson(p).steps]
    tabs = {s.tab for s in steps}
    assert {"mesh", "inspector", "reconstruction", "noise", "smoothing"} <= tabs
    meshes = {s.mesh for s in steps}
    # a mesh without an odd–odd edge and a 3-colourable one (the two failures of Sec. 4.2)
    assert "icosphere:2" in meshes and "torus:9x6" in meshes


@pytest.mark.parametrize("path", builtin_lessons(), ids=lambda p: p.name)
def test_every_builtin_step_is_complete(path):
    lesson = load_lesson(path)
    assert lesson.title and len(lesson) >= 10
    for number, step in enumerate(lesson.steps, start=1):
        assert step.tab in TABS, number
        assert step.camera is None or step.camera in CAMERA_PRESETS
        assert step.title and step.text and step.equation
        sentences = step.text.count(". ") + 1
        assert 2 <= sentences <= 4, f"step {number}: {sentences} sentences"
        assert equation_problem(step.equation) is None
        assert step.counts, f"step {number} declares no counts"
        assert step.line is not None


@pytest.mark.parametrize("path", builtin_lessons(), ids=lambda p: p.name)
def test_every_builtin_step_declares_the_counts_of_its_mesh(path):
    lesson = load_lesson(path)
    for number, step in enumerate(lesson.steps, start=1):
        source = resolve_mesh(step.mesh, path.parent)
        mesh = load_mesh(source.path) if source.kind == "file" else mesh_from_spec(source.spec)
        have = {"vertices": mesh.n_vertices, "faces": mesh.n_faces, "edges": mesh.n_edges}
        for key, value in step.counts.items():
            assert have[key] == value, f"step {number}: {key}"


def test_the_builtin_lesson_knows_the_cow():
    steps = load_lesson(builtin_lessons()[0]).steps
    cow = next(s for s in steps if s.mesh == "cow.off")
    # the default mesh of the app, counted when it was chosen (assets/manifest.json)
    assert cow.counts["vertices"] == 2904 and cow.counts["faces"] == 5804


# ------------------------------------------------------------------------ mesh sources
def test_mesh_sources_are_generators_files_next_to_the_lesson_or_assets(tmp_path):
    assert resolve_mesh("icosphere:2").kind == "generator"
    assert resolve_mesh("torus:9x6").spec == "torus:9x6"
    write_mesh(tmp_path / "octa.ply", octahedron())
    local = resolve_mesh("octa.ply", tmp_path)
    assert local.kind == "file" and local.path == (tmp_path / "octa.ply").resolve()
    asset = resolve_mesh("cow.off", tmp_path)
    assert asset.kind == "file" and asset.path.name == "cow.off"
    with pytest.raises(LessonError, match=r"nope\.ply"):
        resolve_mesh("nope.ply", tmp_path)


def test_a_lesson_with_a_mesh_file_of_its_own_loads(tmp_path):
    write_mesh(tmp_path / "octa.ply", octahedron())
    path = write(tmp_path, lesson_text(GOOD_STEP.replace('"icosahedron"', '"octa.ply"')))
    lesson = load_lesson(path)
    assert lesson.steps[0].mesh == "octa.ply" and lesson.path == path


def test_optional_keys_are_parsed(tmp_path):
    step = GOOD_STEP.replace('"mesh"', '"reconstruction"') + textwrap.dedent(
        """
        camera = "iso"
        params = { method = "paper", "kernel_sliders.0" = 3, step_slider = 4 }
        highlight = "step_slider"
        counts = { vertices = 12, faces = 20 }
        """
    )
    lesson = parse_lesson(lesson_text(step, header='title = "T"\ndescription = "D"\n'))
    s = lesson.steps[0]
    assert s.camera == "iso" and s.highlight == ("step_slider",)
    assert s.params == {"method": "paper", "kernel_sliders.0": 3, "step_slider": 4}
    assert s.counts == {"vertices": 12, "faces": 20}
    assert lesson.description == "D"


# ------------------------------------------------------------------------ errors
def test_a_toml_syntax_error_names_the_file_line_and_column(tmp_path):
    text = 'title = "T"\n\n[[step]]\ntitle = "A"\nmesh = cow.off\n'
    path = write(tmp_path, text)
    with pytest.raises(LessonError) as info:
        load_lesson(path)
    err = info.value
    assert err.path == path and err.line == 5 and err.column is not None
    assert str(err).startswith(f"{path}, line 5, column ")
    assert "not valid TOML" in str(err)


def test_a_missing_key_names_the_step_and_its_line(tmp_path):
    broken = GOOD_STEP.replace('tab = "mesh"\n', "")
    text = lesson_text(GOOD_STEP, broken)
    path = write(tmp_path, text)
    with pytest.raises(LessonError) as info:
        load_lesson(path)
    err = info.value
    header_lines = [i + 1 for i, line in enumerate(text.splitlines()) if line == "[[step]]"]
    assert err.step == 2 and err.line == header_lines[1]
    assert "missing required key 'tab'" in str(err)
    assert f"line {header_lines[1]} (step 2)" in str(err)


def test_an_unknown_tab_points_at_its_line(tmp_path):
    text = lesson_text(GOOD_STEP.replace('tab = "mesh"', 'tab = "recon"'))
    path = write(tmp_path, text)
    with pytest.raises(LessonError) as info:
        load_lesson(path)
    tab_line = text.splitlines().index('tab = "recon"') + 1
    assert info.value.line == tab_line and info.value.key == "tab"
    assert "unknown tab 'recon'" in str(info.value) and "reconstruction" in str(info.value)


@pytest.mark.parametrize(
    ("change", "key", "words"),
    [
        (('tab = "mesh"', 'tab = "mesh"\ntabb = "x"'), "tabb", "unknown key 'tabb'"),
        (('tab = "mesh"', 'tab = "mesh"\ncamera = "top"'), "camera", "unknown camera 'top'"),
        (('tab = "mesh"', 'tab = "mesh"\ncounts = { vertices = "12" }'), "counts", "integer"),
        (('tab = "mesh"', 'tab = "mesh"\ncounts = { cells = 3 }'), "counts", "unknown count"),
        (('tab = "mesh"', 'tab = "mesh"\nparams = 3'), "params", "'params' must be a table"),
        (('tab = "mesh"', 'tab = "mesh"\nhighlight = [1]'), "highlight", "array of strings"),
        (('mesh = "icosahedron"', 'mesh = "nowhere.ply"'), "mesh", "nowhere.ply"),
        (('equation = "χ = 2"', 'equation = "$\\\\frac{1$"'), "equation", "mathtext"),
        (('text = "Two sentences. Of text."', 'text = ""'), "text", "non-empty string"),
    ],
)
def test_bad_values_name_the_step_key_and_line(tmp_path, change, key, words):
    step = GOOD_STEP.replace(*change)
    text = lesson_text(GOOD_STEP, GOOD_STEP, step)
    path = write(tmp_path, text)
    with pytest.raises(LessonError) as info:
        load_lesson(path)
    err = info.value
    assert err.step == 3 and err.key == key, str(err)
    assert words in str(err)
    lines = text.splitlines()
    assert lines[err.line - 1].startswith(f"{key} =") or lines[err.line - 1] == "[[step]]"
    assert str(path) in str(err) and "(step 3)" in str(err)


def test_a_file_without_steps_or_title_is_refused(tmp_path):
    with pytest.raises(LessonError, match=r"no \[\[step\]\] table"):
        load_lesson(write(tmp_path, 'title = "T"\n'))
    with pytest.raises(LessonError, match="missing required key 'title'"):
        load_lesson(write(tmp_path, GOOD_STEP))
    with pytest.raises(LessonError, match="unknown key 'author'"):
        load_lesson(write(tmp_path, 'title = "T"\nauthor = "me"\n' + GOOD_STEP))


def test_unreadable_and_non_utf8_files_are_reported(tmp_path):
    with pytest.raises(LessonError, match="cannot read"):
        load_lesson(tmp_path / "absent.toml")
    path = tmp_path / "latin1.toml"
    path.write_bytes(b'title = "T"\n# caf\xe9\n')
    with pytest.raises(LessonError) as info:
        load_lesson(path)
    assert info.value.line == 2 and "UTF-8" in str(info.value)


def test_lesson_errors_are_core_style_errors():
    assert issubclass(LessonError, MeshError) and issubclass(LessonError, ValueError)
