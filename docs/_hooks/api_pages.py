"""MkDocs hook: one API reference page per passym package, listing every module it has.

The pages are generated at build time from the source tree, so a module or package added
later is documented without anyone editing the docs: ``api/<package>.md`` holds the
package's docstring followed by each of its modules (``::: passym.<package>.<module>``), in
the reading order of :data:`ORDER` and then alphabetically; packages missing from the nav
are appended to its "API reference" section.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
SRC = ROOT / "passym"
NAV_SECTION = "API reference"

#: reading order of the packages (others follow alphabetically) and of their modules
PACKAGES = (
    "core",
    "numerics",
    "chains",
    "walkers",
    "experiments",
    "gait",
    "stats",
    "plots",
    "report",
    "cli",
)
ORDER = {
    "chains": (
        "model",
        "io",
        "coefficients",
        "independence",
        "symbolic",
        "compare",
        "design",
        "dynamics",
        "torques",
        "simulate",
        "frequencies",
    ),
    "walkers": (
        "model",
        "io",
        "gait",
        "contact",
        "stepper",
        "batch",
        "cycle",
        "sweep",
        "basin",
        "kmc",
        "compare",
        "match",
        "space",
        "search",
        "distributed",
        "symmetrize",
    ),
    "gait": (
        "c3d",
        "markers",
        "events",
        "trial",
        "protocol",
        "study",
        "synthetic",
        "synthetic_study",
    ),
    "experiments": ("render", "track", "analyse", "friction"),
    "report": ("reproduce", "html"),
    "cli": ("main",),
}


def packages() -> list[str]:
    """passym's subpackages, in reading order."""
    found = sorted(
        p.name
        for p in SRC.iterdir()
        if p.is_dir() and (p / "__init__.py").is_file() and not p.name.startswith("_")
    )
    return [p for p in PACKAGES if p in found] + [p for p in found if p not in PACKAGES]


def modules(package: str) -> list[str]:
    """The modules and subpackages of ``passym.<package>``, in reading order."""
    found = sorted(
        p.stem if p.suffix == ".py" else p.name
        for p in (SRC / package).iterdir()
        if not p.name.startswith("_")
        and (p.suffix == ".py" or (p.is_dir() and (p / "__init__.py").is_file()))
    )
    first = [m for m in ORDER.get(package, ()) if m in found]
    return first + [m for m in found if m not in first]


def page(package: str) -> str:
    """Markdown of ``api/<package>.md``."""
    lines = [
        f"# passym.{package}",
        "",
        f"::: passym.{package}",
        "    options:",
        "      show_root_heading: false",
        "      members: false",
        "",
    ]
    for mod in modules(package):
        lines += [f"::: passym.{package}.{mod}", ""]
    return "\n".join(lines)


def on_config(config: Any, **kwargs: Any) -> Any:
    for item in config.nav or []:
        if isinstance(item, dict) and NAV_SECTION in item:
            entries = item[NAV_SECTION]
            listed = {next(iter(e.values())) if isinstance(e, dict) else e for e in entries}
            for pkg in packages():
                if f"api/{pkg}.md" not in listed:
                    entries.append({f"passym.{pkg}": f"api/{pkg}.md"})
    return config


def on_files(files: Any, config: Any, **kwargs: Any) -> Any:
    from mkdocs.structure.files import File

    for pkg in packages():
        uri = f"api/{pkg}.md"
        old = files.get_file_from_path(uri)
        if old is not None:
            files.remove(old)
        files.append(File.generated(config, uri, content=page(pkg)))
    return files
