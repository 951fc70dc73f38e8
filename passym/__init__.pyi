from . import walkers
__version__: str
__all__: list[str]
