"""Level of detail while the camera moves: large surfaces draw a decimated proxy, with
edges and overlays off, and the full scene comes back once the mouse rests (so a large mesh
rotates at an interactive frame rate).

Like ParaView's LOD rendering: a view whose surface has more than ``face_threshold``
faces swaps each such surface's mapper input for :func:`app.scene.proxy.interaction_proxy`
at the start of a rotation, zoom or pan, and hides line and point actors (dual graph,
chains, seeds, labels) and surface edges of that view. ``restore_delay_ms`` after the last
interaction event the originals return and the views render once at full detail, so a
burst of wheel steps pays for one full render, not one per step.
"""

from __future__ import annotations

from PySide6.QtCore import QObject, QRunnable, QThreadPool, QTimer, Signal

from ..scene.proxy import PROXY_FACES, interaction_proxy
from ..sizes import LARGE_MESH_FACES

FACE_THRESHOLD = LARGE_MESH_FACES
"""Faces above which a surface is drawn as a proxy while the camera moves (app.sizes)."""

RESTORE_DELAY_MS = 200
"""Rest after the last camera event before the full scene is drawn again."""

MAX_CACHED = 8
"""Proxies kept (one per surface shown; rebuilt when the surface changes)."""


class _ProxyJob(QRunnable):
    """Builds one proxy in a pool thread (numpy and VTK data objects only: no rendering)."""

    def __init__(self, lod: InteractionLOD, dataset, mtime: int) -> None:
        super().__init__()
        self.lod, self.dataset, self.mtime = lod, dataset, mtime
        self.target = lod.proxy_faces

    def run(self) -> None:
        import pyvista as pv

        try:
            proxy = interaction_proxy(pv.wrap(self.dataset), self.target)
        except Exception:  # the drag then builds it on the GUI thread and reports
            proxy = None
        self.lod.built.emit((self.dataset, self.mtime, proxy))


class InteractionLOD(QObject):
    """Swaps large surfaces for proxies in a set of views while the camera moves."""

    built = Signal(object)
    """(dataset, mtime, proxy) from a pool thread; queued to the GUI thread."""

    def __init__(
        self,
        face_threshold: int = FACE_THRESHOLD,
        proxy_faces: int = PROXY_FACES,
        restore_delay_ms: int = RESTORE_DELAY_MS,
    ) -> None:
        super().__init__()
        self.enabled = True
        self.face_threshold = face_threshold
        self.proxy_faces = proxy_faces
        self.active = False
        self._swapped: list[tuple[object, object]] = []  # (mapper, original input)
        self._hidden: list[object] = []
        self._edges: list[object] = []  # properties whose edges were on
        self._views: list = []
        self._cache: dict[int, tuple[int, object]] = {}  # id(dataset) -> (mtime, proxy)
        self._pending: set[int] = set()
        self.built.connect(self._built)
        self._timer = QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.setInterval(restore_delay_ms)
        self._timer.timeout.connect(self.restore)

    # ------------------------------------------------------------------ state
    def large(self, view) -> bool:
        """Whether ``view`` shows a surface above the face threshold."""
        return any(_faces(actor) > self.face_threshold for actor in view.actors.values())

    def begin(self, views) -> None:
        """The camera starts moving: draw the large views coarsely until :meth:`end`."""
        self._timer.stop()
        if self.active or not self.enabled:
            return
        large = [v for v in views if v.is_created and v.isVisible() and self.large(v)]
        if not large:
            return
        self.active = True
        self._views = large
        for view in large:
            for actor in view.actors.values():
                self._simplify(actor)

    def prepare(self, views) -> None:
        """Build the proxies of the large surfaces shown in ``views`` in the thread pool,
        so the first drag after a large mesh appears does not wait for them (0.7 s for
        the dual of a 1.25·10⁶-face mesh)."""
        if not self.enabled:
            return
        for view in views:
            if not view.is_created:
                continue
            for actor in view.actors.values():
                dataset = _mapper_input(actor)[1]
                if dataset is None or dataset.GetNumberOfPolys() <= self.face_threshold:
                    continue
                key, mtime = id(dataset), dataset.GetMTime()
                cached = self._cache.get(key)
                if key in self._pending or (cached is not None and cached[0] == mtime):
                    continue
                self._pending.add(key)
                QThreadPool.globalInstance().start(_ProxyJob(self, dataset, mtime))

    def _built(self, result) -> None:
        dataset, mtime, proxy = result
        self._pending.discard(id(dataset))
        if proxy is not None and dataset.GetMTime() == mtime:  # still what is shown
            self._store(id(dataset), mtime, proxy)

    def end(self) -> None:
        """The camera stopped: restore full detail after the delay (a new move cancels it)."""
        if self.active:
            self._timer.start()

    def restore(self) -> None:
        """Put the original datasets, edges and overlays back and render full detail."""
        self._timer.stop()
        if not self.active:
            return
        for mapper, original in self._swapped:
            mapper.SetInputData(original)
        for actor in self._hidden:
            actor.SetVisibility(True)
        for prop in self._edges:
            prop.EdgeVisibilityOn()
        self._swapped, self._hidden, self._edges = [], [], []
        self.active = False
        views, self._views = self._views, []
        for view in views:
            view.render()

    # ------------------------------------------------------------------ one actor
    def _simplify(self, actor) -> None:
        mapper, dataset = _mapper_input(actor)
        if dataset is None or not actor.GetVisibility():
            return
        if dataset.GetNumberOfPolys() == 0:
            actor.SetVisibility(False)  # an overlay: lines or points
            self._hidden.append(actor)
            return
        prop = actor.GetProperty()
        if prop.GetEdgeVisibility():
            prop.EdgeVisibilityOff()
            self._edges.append(prop)
        if dataset.GetNumberOfCells() > self.face_threshold:
            mapper.SetInputData(self._proxy(dataset))
            self._swapped.append((mapper, dataset))

    def _proxy(self, dataset):
        import pyvista as pv

        key, mtime = id(dataset), dataset.GetMTime()
        cached = self._cache.get(key)
        if cached is not None and cached[0] == mtime:
            return cached[1]
        proxy = interaction_proxy(pv.wrap(dataset), self.proxy_faces)
        self._store(key, mtime, proxy)
        return proxy

    def _store(self, key: int, mtime: int, proxy) -> None:
        self._cache.pop(key, None)
        self._cache[key] = (mtime, proxy)
        while len(self._cache) > MAX_CACHED:
            self._cache.pop(next(iter(self._cache)))  # the oldest


def _mapper_input(actor):
    """``(mapper, polydata)`` of an actor, or ``(mapper, None)`` when it draws something
    else (labels, 2D text, an unstructured grid)."""
    mapper = actor.GetMapper() if hasattr(actor, "GetMapper") else None
    get_input = getattr(mapper, "GetInput", None)
    dataset = get_input() if get_input is not None else None
    if dataset is None or not hasattr(dataset, "GetNumberOfPolys"):
        return mapper, None
    return mapper, dataset


def _faces(actor) -> int:
    dataset = _mapper_input(actor)[1]
    return 0 if dataset is None else int(dataset.GetNumberOfPolys())
