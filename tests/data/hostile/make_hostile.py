"""Write the hostile session and lesson files of issue 32 and their manifests.

Each file is something a colleague could share that must not harm the window: a session
(``sessions/*.json``) or a lesson (``lessons/*.toml``). ``MANIFEST.json`` beside them gives,
for every file, the exact message the window's dialog must show after ``<path>: `` (sessions)
or after ``<path>, `` (lessons: the line and step come first), and the window must be as it
was. ``tests/gui/test_hostile_files.py`` opens each through the real window.

    python tests/data/hostile/make_hostile.py
"""

from __future__ import annotations

import json
from pathlib import Path

HERE = Path(__file__).resolve().parent

GOOD_CAMERA = {"position": [3.0, 2.0, 1.0], "focal_point": [0.0, 0.0, 0.0], "up": [0, 0, 1]}


def session(**fields) -> dict:
    return {"schema_version": 1, "mesh": None, "mesh_sha256": None, **fields}


MESH_KEYS = (
    "show_edges, show_vertices, show_normals, show_boundary, show_dual_edges, overlay, palette"
)
SESSIONS: dict[str, tuple[str, str]] = {
    # name: (file text, message after "<path>: ")
    "top_level_list": (
        "[1, 2, 3]",
        "must be a JSON object (a session file), got an array",
    ),
    "panels_list": (
        json.dumps(session(panels=[1, 2])),
        "panels: must be a table of the tabs' parameters by panel, got an array",
    ),
    "camera_without_focal_point": (
        json.dumps(session(camera={"position": [1, 2, 3], "up": [0, 0, 1], "parallel": False})),
        "camera.focal_point: is missing",
    ),
    "camera_position_abc": (
        json.dumps(session(camera={**GOOD_CAMERA, "position": "abc"})),
        "camera.position: must be an array of 3 numbers, got 'abc'",
    ),
    "camera_up_zero": (
        json.dumps(session(camera={**GOOD_CAMERA, "up": [0, 0, 0]})),
        "camera.up: must not be the zero vector",
    ),
    "camera_up_along_the_view": (
        json.dumps(session(camera={**GOOD_CAMERA, "up": [3, 2, 1]})),
        "camera.up: must not point along the direction of view",
    ),
    "camera_focal_point_at_position": (
        json.dumps(session(camera={**GOOD_CAMERA, "focal_point": [3, 2, 1]})),
        "camera.focal_point: must differ from camera.position",
    ),
    "camera_nan": (
        '{"schema_version": 1, "camera": {"position": [NaN, 2, 1], "focal_point": [0, 0, 0], '
        '"up": [0, 0, 1]}}',
        "camera.position.0: must be a finite number, got nan",
    ),
    "camera_infinite": (
        '{"schema_version": 1, "camera": {"position": [3, 2, 1], "focal_point": [0, Infinity, '
        '0], "up": [0, 0, 1]}}',
        "camera.focal_point.1: must be a finite number, got inf",
    ),
    "camera_huge": (
        json.dumps(session(camera={**GOOD_CAMERA, "position": [1e300, 0, 0]})),
        "camera.position.0: must be at most 1e+15 in size, got 1e+300",
    ),
    "smoothing_k_1e30": (
        json.dumps(session(panels={"SmoothingPanel": {"k": 1e30}})),
        "panels.SmoothingPanel.k: must be a whole number from 0 to 100, got 1e+30",
    ),
    "smoothing_seed_1e20": (
        json.dumps(session(panels={"SmoothingPanel": {"seed": 1e20}})),
        "panels.SmoothingPanel.seed: must be a whole number from 0 to 2147483647, got 1e+20",
    ),
    "smoothing_mu_positive": (
        json.dumps(session(panels={"SmoothingPanel": {"mu": 2.0}})),
        "panels.SmoothingPanel.mu: must be a number from -1 to 0, got 2.0",
    ),
    "claims_lambda_abc": (
        json.dumps(session(panels={"ClaimsPanel": {"lambda": "abc", "mu": -0.5}})),
        "panels.ClaimsPanel.lambda: must be a number above 0 and at most 2, got 'abc'",
    ),
    "unknown_panel": (
        json.dumps(session(panels={"QObject": {}})),
        "panels.QObject: is not a known key (known: MeshPanel, ReconstructionPanel, "
        "NoisePanel, SmoothingPanel, InspectorPanel, ClaimsPanel, LearnPanel)",
    ),
    "panel_method_name": (
        json.dumps(session(panels={"MeshPanel": {"deleteLater": True}})),
        f"panels.MeshPanel.deleteLater: is not a known key (known: {MESH_KEYS})",
    ),
    "half_valid": (
        # the valid MeshPanel part must not be applied when a later part is refused
        json.dumps(
            session(
                tab="Claims",
                panels={
                    "MeshPanel": {"show_edges": False, "show_vertices": True},
                    "SmoothingPanel": {"k": -3},
                },
            )
        ),
        "panels.SmoothingPanel.k: must be a whole number from 0 to 100, got -3",
    ),
    "schema_version_2": (
        json.dumps({**session(), "schema_version": 2}),
        "schema_version: must be a whole number from 1 to 1, got 2",
    ),
    "deep_nesting": (
        '{"panels": ' + "[" * 5000 + "]" * 5000 + "}",
        "not a session file: arrays and tables are nested more than 16 levels deep "
        "(a real file has 3)",
    ),
    "not_json": (
        "mesh = cow.off\n",
        "not a session file: not valid JSON (Expecting value, line 1, column 1)",
    ),
}

STEP = """
[[step]]
title = "A step"
mesh = "icosahedron"
tab = "{tab}"
params = {params}
text = "One. Two."
equation = "x"
"""


def lesson(*steps: str) -> str:
    return 'title = "Hostile"\n' + "".join(steps)


def step(tab: str = "mesh", params: str = "{ overlay = true }", **replace) -> str:
    text = STEP.format(tab=tab, params=params)
    for key, value in replace.items():
        text = text.replace(f'{key} = "icosahedron"' if key == "mesh" else f"{key} = ", value)
    return text


MESH_PARAMS = MESH_KEYS
SMOOTHING = "smoothing"
LESSONS: dict[str, tuple[str, str]] = {
    # name: (file text, message after "<path>, ")
    "delete_later": (
        lesson(step(params="{ deleteLater = true }")),
        "line 7 (step 1): params: 'deleteLater' is not a parameter of the mesh tab (a lesson "
        f"may set: {MESH_PARAMS})",
    ),
    "hide": (
        lesson(step(params="{ hide = true }")),
        "line 7 (step 1): params: 'hide' is not a parameter of the mesh tab (a lesson may set: "
        f"{MESH_PARAMS})",
    ),
    "runner_cancel": (
        lesson(step(), step(params='{ "runner.cancel" = "open" }')),
        "line 15 (step 2): params: 'runner.cancel' is not a parameter of the mesh tab (a "
        f"lesson may set: {MESH_PARAMS})",
    ),
    "step_slider_1e30": (
        lesson(step(tab="reconstruction", params="{ step_slider = 1e30 }")),
        "line 7 (step 1): params.step_slider: must be a whole number from 0 to 2147483647, "
        "got 1e+30",
    ),
    "k_inf": (
        lesson(
            step(tab=SMOOTHING, params="{ set_parameters = { lam = 0.6, mu = -0.5, k = inf } }")
        ),
        "line 7 (step 1): params.set_parameters.k: must be a whole number from 0 to 100, got inf",
    ),
    "mu_positive": (
        lesson(step(tab=SMOOTHING, params="{ set_parameters = { lam = 0.6, mu = 2.0 } }")),
        "line 7 (step 1): params.set_parameters.mu: must be a number from -1 to 0, got 2.0",
    ),
    "set_parameters_extra_argument": (
        lesson(
            step(tab=SMOOTHING, params="{ set_parameters = { lam = 0.6, mu = -0.5, self = 1 } }")
        ),
        "line 7 (step 1): params.set_parameters.self: is not a known key (known: lam, mu, k)",
    ),
    "select_vertex_without_vertex": (
        lesson(step(tab="inspector", params="{ select_vertex = { zoom = true } }")),
        "line 7 (step 1): params.select_vertex.vertex: is missing",
    ),
    "epsilon_nan": (
        lesson(step(tab="noise", params="{ epsilon = nan }")),
        "line 7 (step 1): params.epsilon: must be a finite number, got nan",
    ),
    "button_false": (
        lesson(step(tab="claims", params="{ run_button = false }")),
        "line 7 (step 1): params.run_button: can only be true (press it), got false",
    ),
    "deep_nesting": (
        lesson(step()) + "\n[extra]\nx = " + "[" * 5000 + "]" * 5000 + "\n",
        "arrays and tables are nested more than 16 levels deep (a real file has 3)",
    ),
    "equation_3000_fractions": (
        lesson(step()).replace('equation = "x"', 'equation = "$' + r"\\frac{a}{b}" * 3000 + '$"'),
        "line 9 (step 1): 'equation' is 33,002 characters long, more than the limit of 400",
    ),
    "steps_201": (
        lesson(*[step()] * 201),
        "line 1603 (step 201): the lesson has 201 steps, more than the limit of 200",
    ),
    "icosphere_8": (
        lesson(step(mesh='mesh = "icosphere:8"')),
        "line 5 (step 1): mesh 'icosphere:8' would have 1,310,720 faces, more than the limit "
        "of 250,000 for a lesson's generated mesh (save a large mesh to a file and name the "
        "file)",
    ),
    "icosphere_10": (
        lesson(step(mesh='mesh = "icosphere:10"')),
        "line 5 (step 1): mesh 'icosphere:10' would have 20,971,520 faces, more than the "
        "limit of 250,000 for a lesson's generated mesh (save a large mesh to a file and name "
        "the file)",
    ),
}


def main() -> None:
    for folder, files, suffix in (("sessions", SESSIONS, ".json"), ("lessons", LESSONS, ".toml")):
        out = HERE / folder
        out.mkdir(exist_ok=True)
        manifest = {}
        for name, (text, message) in files.items():
            (out / f"{name}{suffix}").write_text(text, encoding="utf-8")
            manifest[f"{name}{suffix}"] = message
        (out / "MANIFEST.json").write_text(
            json.dumps(manifest, indent=2, ensure_ascii=False) + "\n"
        )


if __name__ == "__main__":
    main()
