"""Walkers chapter, section 5: an animation of the base walker (GIF, embedded) and a still
frame."""

from __future__ import annotations

import base64
from typing import Any

from ...plots.chains import new_figure
from ...plots.walkers import (
    animate_walk,
    walker_frame,
)
from ...walkers import cycle as cyc
from ...walkers.gait import sample_walk, walk
from ...walkers.model import Walker
from ..html import Markup, Section, escape
from ..html import units as units_line
from .common import (
    ANIM_DPI,
    MAX_GIF_BYTES,
    SAMPLE_RATE,
    Out,
)


# -- 5. animation --------------------------------------------------------------------------------
def gif_figure(gif: bytes, caption: str, href: str, alt: str) -> Markup:
    """An embedded GIF (base64 data URI) with a caption and a link to the file.

    Parameters
    ----------
    gif : bytes
        The GIF file's content.
    caption : str
        Figure caption; the link follows it.
    href : str
        Link to the GIF file (relative to the report).
    alt : str
        Alternative text.

    Returns
    -------
    Markup
        The ``<figure>`` element.

    Raises
    ------
    ValueError
        If ``gif`` does not start with a GIF signature.
    """
    if not gif.startswith((b"GIF87a", b"GIF89a")):
        raise ValueError("not GIF data")
    uri = "data:image/gif;base64," + base64.b64encode(gif).decode("ascii")
    return Markup(
        f'<figure><img src="{uri}" alt="{escape(alt)}"><figcaption>'
        f'{escape(caption)} <a href="{escape(href)}">{escape(href)}</a>'
        "</figcaption></figure>"
    )


def section_animation(
    out: Out, base: Walker, gait: cyc.Cycle, steps: int, fps: float
) -> tuple[Section, dict[str, Any]]:
    """An animation of the base walker on its gait (GIF, embedded) and a still frame.

    Parameters
    ----------
    out : Out
    base : passym.walkers.model.Walker
        The base walker.
    gait : passym.walkers.cycle.Cycle
        Its stable gait, from which it walks.
    steps : int
        Steps animated.
    fps : float
        Frames per second of the GIF (real time).

    Returns
    -------
    tuple of (Section, dict of str to object)
        The section and its summary: the GIF's file, size in bytes, steps and fps.

    Raises
    ------
    RuntimeError
        If the GIF is larger than :data:`MAX_GIF_BYTES`.
    """
    out.progress("walkers: animation")
    sec = Section("Animation", id="walkers-animation")
    sec.add(
        units_line(
            f"world frame in m (x down the slope's direction, y up); real time at "
            f"{fps:g} frames per second; slope ticks every 0.5 m."
        )
    )
    w = walk(base, gait.state, stance=gait.stance, steps=steps)
    trajs = sample_walk(base, w, rate=SAMPLE_RATE)
    path = animate_walk(base, trajs, out.dir / "base_walk.gif", fps=fps, dpi=ANIM_DPI)
    rel = out.record(path)
    gif = path.read_bytes()
    if len(gif) > MAX_GIF_BYTES:
        raise RuntimeError(f"the animation is {len(gif)} bytes, above {MAX_GIF_BYTES}")
    sec.add(
        gif_figure(
            gif,
            f"The base walker walking {steps} steps on its stable gait "
            "(computed; left leg blue, right red, stance leg thick, discs sized "
            "by mass; the camera follows the hip). File:",
            rel,
            f"animation of {base.name}",
        )
    )
    k = min(1, len(trajs) - 1)
    tr = trajs[k]
    i = tr.t.size // 4
    fig = new_figure(6.0, 4.0)
    walker_frame(
        fig.add_subplot(),
        base,
        tr.y[i],
        tr.foot_x,
        stance=tr.stance,
        slope_extent=1.6,
        time=float(sum(t.t[-1] for t in trajs[:k]) + tr.t[i]),
    )
    sec.add(
        out.figure(
            "base_walk_still.png",
            fig,
            f"Still frame: a quarter into step {k + 1} ({tr.stance} stance).",
        )
    )
    return sec, {"file": rel, "bytes": len(gif), "steps": steps, "fps": fps}
