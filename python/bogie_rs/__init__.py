"""bogie_rs: hunting stability of a two-axle railway bogie, with a Rust core.

The model is the 4-DOF bogie of O.T. Sen, "Assessment of a simplified wheel/rail contact
model and Kalker's linear theory from the perspective of hunting instability", Railway
Engineering 14 (2021) 87-98, doi:10.47072/demiryolu.860789: lateral displacement and yaw
of two elastically coupled wheelsets on conical wheels, with linear creep forces.

Quick start::

    >>> import bogie_rs as br
    >>> p = br.BogieParams()                  # the shipped default set
    >>> round(br.critical_speed(p), 2)        # m/s
    59.22
    >>> br.eigenvalues(p, 60.0).shape         # 8 complex eigenvalues of eq 15
    (8,)

Units are SI throughout: m, rad, kg, N, s, and speeds in m/s.
"""

from ._core import __version__
from .compare import compare_models
from .contact import (
    contact_patch,
    hertz_coefficients,
    kalker_coefficients,
    linearised_creep,
    mu_from_contact,
)
from .creep import creep_forces
from .creep_law import CreepLaw
from .errors import (
    ConvergenceError,
    FlangeClearanceWarning,
    InternalError,
    NonFiniteError,
    NumericalError,
    TrivialMultiplierWarning,
)
from .flange import flange_force
from .linear_stability import (
    critical_mode,
    critical_speed,
    hopf_points,
    stability,
    stability_intervals,
)
from .maps import critical_speed_grid, critical_speeds, stability_map
from .model import (
    STATE_NAMES,
    STATE_UNITS,
    SystemMatrices,
    damp,
    eigenvalues,
    modal_properties,
    state_matrix,
    system_matrices,
)
from .nonlinear_sensitivity import nonlinear_sensitivities
from .optimise import optimise
from .params import PARAMETERS, BogieParams, ParameterInfo
from .periodic import bifurcation_diagram, nonlinear_critical_speed, periodic_orbit
from .plotting import (  # matplotlib is imported only when a plot function is called
    plot_bifurcation_diagram,
    plot_eigenvalues,
    plot_mode_shape,
    plot_sensitivities,
    plot_stability_map,
    plot_time_history,
)
from .results import orbit as _orbit
from .results.bifurcation import (
    BifurcationDiagram,
    NonlinearCriticalSpeed,
    PeriodicOrbit,
    SpecialPoint,
)
from .results.comparison import ModelComparison
from .results.contact import ContactPatch
from .results.maps import CriticalSpeedGrid, StabilityMap
from .results.monte_carlo import MonteCarloResult, Probability
from .results.nonlinear_map import NonlinearStabilityMap
from .results.nonlinear_sensitivity import NonlinearSensitivities, NonlinearSensitivityRow
from .results.optimisation import Iterate, ModeSwitch, OptimisationResult
from .results.sensitivity import Sensitivities, SensitivityRow
from .results.simulation import ContactHistory, Simulation
from .results.stability import CriticalMode, HopfPoint, StabilityAnalysis
from .sensitivity import SensitivityError, sensitivities
from .simulate import DEFAULT_X0, contact_history, simulate
from .tracking import track_modes
from .uncertainty import monte_carlo

_orbit.use_simulate(simulate)  # for PeriodicOrbit.simulation(): the results compute nothing

__all__ = [
    "DEFAULT_X0",
    "PARAMETERS",
    "STATE_NAMES",
    "STATE_UNITS",
    "BifurcationDiagram",
    "BogieParams",
    "ContactHistory",
    "ContactPatch",
    "ConvergenceError",
    "CreepLaw",
    "CriticalMode",
    "CriticalSpeedGrid",
    "FlangeClearanceWarning",
    "HopfPoint",
    "InternalError",
    "Iterate",
    "ModeSwitch",
    "ModelComparison",
    "MonteCarloResult",
    "NonFiniteError",
    "NonlinearCriticalSpeed",
    "NonlinearSensitivities",
    "NonlinearSensitivityRow",
    "NonlinearStabilityMap",
    "NumericalError",
    "OptimisationResult",
    "ParameterInfo",
    "PeriodicOrbit",
    "Probability",
    "Sensitivities",
    "SensitivityError",
    "SensitivityRow",
    "Simulation",
    "SpecialPoint",
    "StabilityAnalysis",
    "StabilityMap",
    "SystemMatrices",
    "TrivialMultiplierWarning",
    "__version__",
    "bifurcation_diagram",
    "compare_models",
    "contact_history",
    "contact_patch",
    "creep_forces",
    "critical_mode",
    "critical_speed",
    "critical_speed_grid",
    "critical_speeds",
    "damp",
    "eigenvalues",
    "flange_force",
    "hertz_coefficients",
    "hopf_points",
    "kalker_coefficients",
    "linearised_creep",
    "modal_properties",
    "monte_carlo",
    "mu_from_contact",
    "nonlinear_critical_speed",
    "nonlinear_sensitivities",
    "optimise",
    "periodic_orbit",
    "plot_bifurcation_diagram",
    "plot_eigenvalues",
    "plot_mode_shape",
    "plot_sensitivities",
    "plot_stability_map",
    "plot_time_history",
    "sensitivities",
    "simulate",
    "stability",
    "stability_intervals",
    "stability_map",
    "state_matrix",
    "system_matrices",
    "track_modes",
]
