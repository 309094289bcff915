"""Faces a closed solid turns away from the camera, left out of the renders of large meshes.

In software OpenGL (llvmpipe, every machine without a GPU) a frame of a 10⁶-face mesh is
bound by setting up its triangles, most of them smaller than a pixel. Seen from a point
outside a closed, consistently oriented surface whose components enclose positive
volumes (outward normals), the first face any ray meets is turned towards the ray:
before it the ray was outside every component. Faces turned away are therefore always
behind another face, and culling them does not change the picture, except for a few
pixels of depth ties along silhouettes. It halves the triangles set up: on the
1,485,824-face cow at 800×700 a frame of the primal takes 0.33 s instead of 0.59 s, and
one of its dual (742,914 polygons, 2.97·10⁶ triangles) 0.57 s instead of 0.97 s.

A point outside the actor's bounding box is outside the surface, so culling is on only
while the camera is outside that box; inside it (zoomed into the mesh) every face is drawn,
as without culling. An inward-oriented solid (all volumes negative) culls its front faces
instead. The decimated proxy drawn while the camera moves (:mod:`app.gui.interaction`)
need not be closed and is never culled. A self-intersecting surface can break the
argument above, which is why :class:`FaceCulling` is a View menu toggle (on by default)
and only meshes above the level-of-detail threshold use it.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from ...core.mesh import TriMesh

HiddenSide = Literal["back", "front"]

VOLUME_TOLERANCE = 1e-9
"""A component whose ``|volume|`` is below this fraction of the cube on its mesh's
bounding-box diagonal (a flat, doubled sheet) has no inside: no culling."""


def hidden_side(mesh: TriMesh) -> HiddenSide | None:
    """The side of ``mesh``'s faces never seen from outside it: ``"back"`` for a closed
    mesh whose components all enclose a positive volume, ``"front"`` for one whose
    components are all inward-oriented, ``None`` otherwise (a boundary, a flat or mixed
    component, no faces)."""
    if mesh.n_faces == 0 or not mesh.is_closed:
        return None
    volumes = mesh.component_volumes
    floor = VOLUME_TOLERANCE * mesh.bounding_box_diagonal**3
    if floor == 0.0 or not np.all(np.isfinite(volumes)):
        return None
    if np.all(volumes > floor):
        return "back"
    if np.all(volumes < -floor):
        return "front"
    return None


class FaceCulling:
    """Culls the hidden side of registered actors, on each render of their renderer,
    while the camera is outside the actor's bounds (:data:`enabled` switches it off)."""

    def __init__(self) -> None:
        self.enabled = True
        self._actors: dict[int, tuple[object, object, HiddenSide, object]] = {}
        """By ``id(actor)``: its renderer, the actor, the side culled and the dataset it
        showed when registered (the proxy drawn while the camera moves is not it)."""
        self._observed: dict[int, object] = {}  # (held: an id is not reused meanwhile)

    def set(self, renderer, actor, side: HiddenSide | None) -> None:
        """Cull ``side`` of ``actor`` (shown by ``renderer``) from now on; ``None`` never."""
        if side is None:
            self.forget(actor)
            _apply(actor, None)
            return
        entry = (renderer, actor, side, actor.GetMapper().GetInput())
        self._actors[id(actor)] = entry
        if id(renderer) not in self._observed:
            self._observed[id(renderer)] = renderer
            renderer.AddObserver("StartEvent", self._before_render)
        self._update(entry)

    def forget(self, actor) -> None:
        """Stop handling ``actor`` (removed from its view)."""
        self._actors.pop(id(actor), None)

    def set_enabled(self, enabled: bool) -> None:
        self.enabled = enabled
        for entry in self._actors.values():
            self._update(entry)

    def _before_render(self, renderer, _event) -> None:
        for entry in list(self._actors.values()):
            owner, actor = entry[0], entry[1]
            if owner is not renderer:
                continue
            if renderer.HasViewProp(actor):
                self._update(entry)
            else:  # removed from its view since
                self.forget(actor)

    def _update(self, entry: tuple[object, object, HiddenSide, object]) -> None:
        renderer, actor, side, dataset = entry
        cull = (
            self.enabled
            and actor.GetMapper().GetInput() is dataset  # not the proxy: it need not be closed
            and _outside(renderer.GetActiveCamera().GetPosition(), actor)
        )
        _apply(actor, side if cull else None)


def _outside(position, actor) -> bool:
    """Whether ``position`` lies outside ``actor``'s bounding box."""
    x0, x1, y0, y1, z0, z1 = actor.GetBounds()
    x, y, z = position
    return not (x0 <= x <= x1 and y0 <= y <= y1 and z0 <= z <= z1)


def _apply(actor, side: HiddenSide | None) -> None:
    prop = actor.GetProperty()
    prop.SetBackfaceCulling(side == "back")  # VTK's setters leave an unchanged value's
    prop.SetFrontfaceCulling(side == "front")  # modification time alone (no re-render)
