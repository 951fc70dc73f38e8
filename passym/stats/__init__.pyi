from .anova import Anova as Anova
from .anova import AnovaRow as AnovaRow
from .anova import anova as anova
from .posthoc import Comparison as Comparison
from .posthoc import MarginalMean as MarginalMean
from .posthoc import Posthoc as Posthoc
from .posthoc import tukey_kramer as tukey_kramer
