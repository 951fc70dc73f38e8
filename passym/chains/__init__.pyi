from .coefficients import ChainCoefficients as ChainCoefficients
from .coefficients import coefficients as coefficients
from .coefficients import kmc_values as kmc_values
from .coefficients import partner_of as partner_of
from .compare import Comparison as Comparison
from .compare import KmcDiff as KmcDiff
from .compare import best_common_scale as best_common_scale
from .compare import compare_chains as compare_chains
from .constants import KMC_UNITS as KMC_UNITS
from .design import Addition as Addition
from .design import AdditionResult as AdditionResult
from .design import AdditionStatus as AdditionStatus
from .design import Design as Design
from .design import DesignResult as DesignResult
from .design import DesignStatus as DesignStatus
from .design import check_additions as check_additions
from .design import design_additions as design_additions
from .design import design_matched as design_matched
from .design import round_chain as round_chain
from .design import save_designs as save_designs
from .design import save_device as save_device
from .dynamics import (
    energy as energy,
)
from .frequencies import dominant_frequency as dominant_frequency
from .frequencies import equilibrium as equilibrium
from .frequencies import small_angle_frequencies as small_angle_frequencies
from .independence import RankCheck as RankCheck
from .independence import counts as counts
from .independence import independent_names as independent_names
from .independence import rank_check as rank_check
from .independence import relation_residuals as relation_residuals
from .independence import relations as relations
from .io import chain_from_dict as chain_from_dict
from .io import chain_to_dict as chain_to_dict
from .io import load_chain as load_chain
from .io import save_chain as save_chain
from .kmc_summary import KmcSummary as KmcSummary
from .kmc_summary import kmc_summary as kmc_summary
from .lyapunov import LyapunovEstimate as LyapunovEstimate
from .lyapunov import lyapunov_exponent as lyapunov_exponent
from .model import STANDARD_GRAVITY as STANDARD_GRAVITY
from .model import Chain as Chain
from .model import Link as Link
from .model import PointMass as PointMass
from .model import Rod as Rod
from .printed import PrintedTable as PrintedTable
from .printed import TypoCandidate as TypoCandidate
from .printed import TypoDiagnosis as TypoDiagnosis
from .printed import load_printed_tables as load_printed_tables
from .printed import typo_diagnosis as typo_diagnosis
from .rolling import pack_rolling as pack_rolling
from .rolling import rolling_energy as rolling_energy
from .rolling import rolling_rhs as rolling_rhs
from .simulate import SimulationStatus as SimulationStatus
from .simulate import Trajectory as Trajectory
from .simulate import simulate as simulate
from .simulation_set import SimulationSet as SimulationSet
from .simulation_set import SystemRun as SystemRun
from .simulation_set import simulate_systems as simulate_systems
from .symbolic import (
    symbolic_kmc as symbolic_kmc,
)
from .torques import PASSIVE as PASSIVE
from .torques import TorqueModel as TorqueModel
