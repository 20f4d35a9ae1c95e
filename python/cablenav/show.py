"""3-D view of a cable robot: ``cablenav show`` and :func:`show`.

Draws the base anchors and their winches, the platform (its body when the problem file gives ``platform.shape``,
else the polygon of its anchors), the six cables coloured by their tension margin, the obstacles, and the path of
the platform's origin; at one pose, or at a few poses along a path (earlier ones ghosted). ``animate`` plays the
path (matplotlib's animation: Pillow writes GIF, ffmpeg MP4) above a strip of the tension envelope that follows
the current pose. The geometry (obstacle placements, meshes, the platform body) comes from the C++ problem
(``_core.collision_geometry``); whether a pose collides is FCL's answer (``_core.collision_check_pose``).

Coordinates are the base frame of the problem file, z pointing down (gravity +z in the paper's cases): the z axis
is drawn inverted so that the platform hangs below its winches.
"""

from __future__ import annotations

import os
from typing import Dict, List, Optional, Sequence, Union

import numpy as np

from . import _core

#: cable colour map: tension margin normalised by the tension range, red (<= 0) .. green (>= MARGIN_FULL)
MARGIN_FULL = 0.25
GHOST_ALPHA = 0.22


def _problem(problem):
    if isinstance(problem, (str, os.PathLike)):
        return _core.load_problem(os.fspath(problem))
    return problem


def _poses(q) -> np.ndarray:
    a = np.ascontiguousarray(np.asarray(q, dtype=float).reshape(-1, 6))
    if not np.isfinite(a).all():
        raise _core.InputError("poses: expected finite numbers x, y, z, phi, theta, sigma")
    return a


def _rotation(problem, q) -> np.ndarray:
    return np.asarray(_core.rotation(float(q[3]), float(q[4]), float(q[5]), problem.orientation))


# ------------------------------------------------------------------------------------------- surfaces


def _box_faces(size) -> List[np.ndarray]:
    sx, sy, sz = 0.5 * np.asarray(size, dtype=float)
    c = np.array([[x, y, z] for x in (-sx, sx) for y in (-sy, sy) for z in (-sz, sz)])
    idx = [(0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5)]
    return [c[list(f)] for f in idx]


def _sphere_faces(r: float, n: int = 14) -> List[np.ndarray]:
    u = np.linspace(0, 2 * np.pi, 2 * n + 1)
    v = np.linspace(0, np.pi, n + 1)
    P = lambda a, b: r * np.array([np.cos(a) * np.sin(b), np.sin(a) * np.sin(b), np.cos(b)])  # noqa: E731
    faces = []
    for i in range(len(u) - 1):
        for j in range(len(v) - 1):
            faces.append(np.array([P(u[i], v[j]), P(u[i + 1], v[j]), P(u[i + 1], v[j + 1]), P(u[i], v[j + 1])]))
    return faces


def _cylinder_faces(r: float, h: float, n: int = 24) -> List[np.ndarray]:
    a = np.linspace(0, 2 * np.pi, n + 1)
    ring = lambda z: np.column_stack([r * np.cos(a), r * np.sin(a), np.full_like(a, z)])  # noqa: E731
    lo, hi = ring(-h / 2), ring(h / 2)
    faces = [np.array([lo[i], lo[i + 1], hi[i + 1], hi[i]]) for i in range(n)]
    faces += [lo[:-1], hi[:-1]]
    return faces


def shape_faces(shape: Dict) -> List[np.ndarray]:
    """Polygons (in the frame the shape is placed in) of a shape dict from ``_core.collision_geometry``."""
    kind, size = shape["kind"], np.asarray(shape["size"], dtype=float)
    if kind == "box":
        faces = _box_faces(size)
    elif kind == "sphere":
        faces = _sphere_faces(size[0])
    elif kind == "cylinder":
        faces = _cylinder_faces(size[0], size[1])
    else:
        v, t = np.asarray(shape["vertices"]), np.asarray(shape["triangles"])
        faces = list(v[t])
    T = np.asarray(shape["placement"], dtype=float)
    return [f @ T[:3, :3].T + T[:3, 3] for f in faces]


# ------------------------------------------------------------------------------------------- the scene


class Scene:
    """Everything drawn, computed once per problem: geometry, anchors, tension limits."""

    def __init__(self, problem):
        self.problem = _problem(problem)
        self.geometry = _core.collision_geometry(self.problem)
        self.a = np.asarray(self.problem.base_anchors, dtype=float)
        self.b = np.asarray(self.problem.platform_anchors, dtype=float)
        self.tension_limits = np.asarray(self.problem.tension_limits, dtype=float)
        self.obstacle_faces = []
        if self.geometry is not None:
            for o in self.geometry["obstacles"]:
                self.obstacle_faces.append((o["name"], shape_faces(o)))
            self.platform_faces = shape_faces(self.geometry["platform"]) if self.geometry["platform"] else None
        else:
            self.platform_faces = None

    def cable_ends(self, q) -> np.ndarray:
        R = _rotation(self.problem, q)
        return np.asarray(q[:3]) + self.b @ R.T

    def margins(self, poses: np.ndarray) -> np.ndarray:
        """Tension margin of every cable, min(fmin - f_lo, f_hi - fmax), normalised by f_hi - f_lo: (K, 6)."""
        e = _core.evaluate_poses(self.problem.model, _poses(poses))
        fmin, fmax = np.array(e.fmin), np.array(e.fmax)
        lo, hi = self.tension_limits[:, 0], self.tension_limits[:, 1]
        m = np.minimum(fmin - lo, hi - fmax) / (hi - lo)
        m[~np.isfinite(m)] = -1.0  # singular J: no tensions
        return m

    def collision(self, q) -> Optional[Dict]:
        if self.geometry is None:
            return None
        return _core.collision_check_pose(self.problem, np.asarray(q, dtype=float))

    def bounds(self, poses: np.ndarray) -> np.ndarray:
        pts = [self.a, poses[:, :3]]
        for q in poses[:: max(1, len(poses) // 20)]:
            pts.append(self.cable_ends(q))
        for _, faces in self.obstacle_faces:
            pts.append(np.vstack(faces))
        P = np.vstack(pts)
        lo, hi = P.min(axis=0), P.max(axis=0)
        pad = 0.05 * float(np.max(hi - lo)) + 1e-9
        return np.array([lo - pad, hi + pad])


def _margin_colour(m: float):
    from matplotlib import cm

    return cm.RdYlGn(float(np.clip(m / MARGIN_FULL, 0.0, 1.0)) * 0.9 + 0.05)


def _draw_robot(ax, scene: Scene, q, margins, alpha: float = 1.0, label_cables: bool = False) -> list:
    """Draw the platform and the cables at pose q; returns the artists."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    artists = []
    ends = scene.cable_ends(q)
    R = _rotation(scene.problem, q)
    width = 2.2 if alpha >= 1 else 1.2
    for i in range(6):
        (ln,) = ax.plot(*np.column_stack([scene.a[i], ends[i]]), color=_margin_colour(margins[i]), lw=width,
                        alpha=alpha, solid_capstyle="round")
        artists.append(ln)
        if label_cables:
            mid = 0.55 * scene.a[i] + 0.45 * ends[i]
            artists.append(ax.text(*mid, f"{i + 1}", fontsize=7, color="#333333"))
    if scene.platform_faces is not None:
        faces = [f @ R.T + q[:3] for f in scene.platform_faces]
        pc = Poly3DCollection(faces, facecolor="#6f8fbf", edgecolor="#3b5078", lw=0.3, alpha=0.55 * alpha)
    else:
        # the platform as the polygon of its anchors (in order around the origin)
        c = scene.b - scene.b.mean(axis=0)
        order = np.argsort(np.arctan2(c[:, 1], c[:, 0]))
        pc = Poly3DCollection([ends[order]], facecolor="#6f8fbf", edgecolor="#3b5078", lw=0.8, alpha=0.55 * alpha)
    ax.add_collection3d(pc)
    artists.append(pc)
    artists.append(ax.scatter(*ends.T, color="#3b5078", s=8 if alpha < 1 else 14, alpha=alpha, depthshade=False))
    return artists


def _draw_static(ax, scene: Scene, poses: np.ndarray) -> None:
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    for name, faces in scene.obstacle_faces:
        ax.add_collection3d(Poly3DCollection(faces, facecolor="#9a9a9a", edgecolor="#555555", lw=0.3, alpha=0.35))
        c = np.vstack(faces).mean(axis=0)
        ax.text(*c, name, fontsize=8, color="#333333")
    # winches: a small square block at each base anchor, the anchor a black triangle
    ax.scatter(*scene.a.T, marker="s", s=70, color="#c9a25e", edgecolor="#6b5020", depthshade=False, label="winches")
    ax.scatter(*scene.a.T, marker="^", s=16, color="black", depthshade=False, label="base anchors")
    if len(poses) > 1:
        ax.plot(*poses[:, :3].T, color="#7a3db8", lw=1.4, label="path of the platform origin")
        ax.scatter(*poses[0, :3], color="#7a3db8", marker="o", s=18, depthshade=False)
        ax.scatter(*poses[-1, :3], color="#7a3db8", marker="*", s=40, depthshade=False)


def _setup_axes(ax, scene: Scene, poses: np.ndarray) -> None:
    lo, hi = scene.bounds(poses)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(hi[2], lo[2])  # z down
    ax.set_box_aspect(tuple(np.maximum(hi - lo, 1e-9)))
    u = scene.problem.units
    ax.set_xlabel(f"x ({u})")
    ax.set_ylabel(f"y ({u})")
    ax.set_zlabel(f"z ({u}, down)")
    ax.view_init(elev=18, azim=-55)


def _colorbar(fig, ax):
    from matplotlib import cm
    from matplotlib.colors import Normalize

    sm = cm.ScalarMappable(norm=Normalize(0, MARGIN_FULL), cmap=cm.RdYlGn)
    cb = fig.colorbar(sm, ax=ax, shrink=0.55, pad=0.08)
    cb.set_label("cable tension margin / (f_hi - f_lo)")


def _status(scene: Scene, q) -> str:
    c = scene.collision(q)
    if c is None:
        return "no geometry"
    if c["collides"]:
        return f"COLLISION: {c['bodies'][0]} and {c['bodies'][1]}"
    return f"collision-free (closest: {c['bodies'][0]} | {c['bodies'][1]}, {c['distance']:.3g} {scene.problem.units})"


def _path_parameter(problem, poses: np.ndarray) -> np.ndarray:
    if len(poses) < 2:
        return np.zeros(len(poses))
    return np.concatenate([[0.0], np.cumsum(np.asarray(_core.step_costs(problem, poses)))])


def _draw_envelope(ax, scene: Scene, poses: np.ndarray):
    e = _core.evaluate_poses(scene.problem.model, poses)
    s = _path_parameter(scene.problem, poses)
    if not (len(s) > 1 and s[-1] > s[0]):
        s = np.arange(len(poses), dtype=float)
    fmin, fmax = np.array(e.fmin), np.array(e.fmax)
    colours = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b"]
    for i in range(6):
        ax.fill_between(s, fmin[:, i], fmax[:, i], color=colours[i], alpha=0.2, lw=0)
        ax.plot(s, fmin[:, i], color=colours[i], lw=0.9, label=f"cable {i + 1}")
        ax.plot(s, fmax[:, i], color=colours[i], lw=0.9)
    for v in (scene.tension_limits[:, 0].min(), scene.tension_limits[:, 1].max()):
        ax.axhline(v, color="black", lw=1.0, ls=(0, (5, 3)))
    ax.set_xlim(s[0], s[-1] if s[-1] > s[0] else s[0] + 1)
    ax.set_xlabel("path length (problem's cost metric)")
    ax.set_ylabel("tension (N)")
    ax.grid(True, color="#dddddd", lw=0.6)
    ax.legend(fontsize=6, ncol=6, loc="upper center", frameon=False)
    return s


def _frames(n: int, count: int) -> np.ndarray:
    return np.unique(np.linspace(0, n - 1, min(n, count)).round().astype(int))


def figure(problem, poses, ghosts: int = 5, title: Optional[str] = None):
    """The still picture: the robot at the last of ``poses`` (a single pose, or a path with ``ghosts`` earlier
    poses drawn faint). Returns the matplotlib figure."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    scene = problem if isinstance(problem, Scene) else Scene(problem)
    poses = _poses(poses)
    fig = plt.figure(figsize=(8.5, 7.5))
    ax = fig.add_subplot(111, projection="3d")
    _draw_static(ax, scene, poses)
    shown = _frames(len(poses), ghosts + 1) if len(poses) > 1 else np.array([0])
    margins = scene.margins(poses[shown])
    for k, idx in enumerate(shown):
        last = k == len(shown) - 1
        _draw_robot(ax, scene, poses[idx], margins[k], alpha=1.0 if last else GHOST_ALPHA, label_cables=last)
    _setup_axes(ax, scene, poses)
    _colorbar(fig, ax)
    what = "pose" if len(poses) == 1 else f"{len(shown)} of {len(poses)} path poses (earlier ones faint)"
    ax.set_title(
        (title or scene.problem.name) + f": {what}\n{_status(scene, poses[shown[-1]])}", fontsize=9
    )
    ax.legend(loc="upper left", fontsize=7, frameon=False)
    return fig


def animate(problem, poses, output: str, frames: int = 60, fps: int = 12, dpi: int = 90) -> int:
    """Play the path in a GIF (Pillow) or MP4 (ffmpeg), a tension-envelope strip below following the current pose.
    Returns the number of frames written."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt
    from matplotlib import animation

    ext = os.path.splitext(output)[1].lower()
    if ext not in (".gif", ".mp4"):
        raise _core.InputError(f"--animate: expected a file name ending in .gif or .mp4, got {output!r}")
    scene = problem if isinstance(problem, Scene) else Scene(problem)
    poses = _poses(poses)
    idx = _frames(len(poses), frames)
    margins = scene.margins(poses[idx])
    fig = plt.figure(figsize=(7.5, 8.5))
    gs = fig.add_gridspec(2, 1, height_ratios=[4, 1.3], hspace=0.25)
    ax = fig.add_subplot(gs[0], projection="3d")
    strip = fig.add_subplot(gs[1])
    _draw_static(ax, scene, poses)
    _setup_axes(ax, scene, poses)
    s = _draw_envelope(strip, scene, poses)
    cursor = strip.axvline(s[idx[0]], color="#7a3db8", lw=1.5)
    moving: list = []

    def draw(k):
        for a in moving:
            a.remove()
        moving.clear()
        moving.extend(_draw_robot(ax, scene, poses[idx[k]], margins[k], label_cables=False))
        moving.append(ax.scatter(*poses[idx[k], :3], color="#7a3db8", s=25, depthshade=False))
        cursor.set_xdata([s[idx[k]], s[idx[k]]])
        ax.set_title(f"{scene.problem.name}: pose {idx[k] + 1} of {len(poses)}\n{_status(scene, poses[idx[k]])}", fontsize=9)
        return moving + [cursor]

    anim = animation.FuncAnimation(fig, draw, frames=len(idx), interval=1000 / fps, blit=False)
    os.makedirs(os.path.dirname(os.path.abspath(output)), exist_ok=True)
    if ext == ".gif":
        writer = animation.PillowWriter(fps=fps)
    else:
        if not animation.FFMpegWriter.isAvailable():
            raise _core.InputError("--animate: writing .mp4 needs ffmpeg (apt-get install ffmpeg); use .gif")
        writer = animation.FFMpegWriter(fps=fps)
    anim.save(output, writer=writer, dpi=dpi)
    plt.close(fig)
    return len(idx)


def show(
    problem,
    path: Union[None, str, os.PathLike, Sequence] = None,
    pose: Optional[Sequence[float]] = None,
    output: Optional[str] = None,
    animate_to: Optional[str] = None,
    ghosts: int = 5,
    frames: int = 60,
    dpi: int = 120,
):
    """3-D view of a problem's robot (see the module's doc).

    Parameters
    ----------
    problem: a :class:`cablenav.Problem` or the path of a problem file.
    path: poses (K, 6) or a path CSV file; drawn with ``ghosts`` earlier poses faint and the origin's path.
    pose: one pose (x, y, z, phi, theta, sigma) to draw instead (default: the problem's start, and its goal faint,
        when neither path nor pose is given).
    output: image to write (.png, .svg, .pdf); animate_to: .gif or .mp4 of the path.

    Returns the figure of the still picture.
    """
    scene = Scene(problem)
    if pose is not None:
        poses = _poses(pose)
    elif path is not None:
        poses = _poses(_core.read_path_csv(os.fspath(path)) if isinstance(path, (str, os.PathLike)) else path)
    else:
        poses = _poses([scene.problem.goal, scene.problem.start])
    fig = figure(scene, poses, ghosts=ghosts)
    if output is not None:
        os.makedirs(os.path.dirname(os.path.abspath(output)), exist_ok=True)
        fig.savefig(output, dpi=dpi, bbox_inches="tight")
    if animate_to is not None:
        if len(poses) < 2:
            raise _core.InputError("--animate: expected a path of at least 2 poses")
        animate(scene, poses, animate_to, frames=frames)
    return fig
