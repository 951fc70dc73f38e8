from . import chains as chains
from . import examples as examples
from . import experiments as experiments
from . import gait as gait
from . import plots as plots
from . import stats as stats
from . import walkers as walkers

__version__: str
__all__: list[str]
