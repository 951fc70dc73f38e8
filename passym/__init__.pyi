from . import walkers as walkers

__version__: str
__all__: list[str]
