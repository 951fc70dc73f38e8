__version__: str
__all__: list[str]
from . import gait as gait
from . import stats as stats
