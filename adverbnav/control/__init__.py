"""Control and estimation: the vehicle model, the NMPC and the moving-horizon estimator.

    Measurement --> Mhe.step --> Estimate(state, theta) --> Mpc.step --> MpcSolution.u
         ^                                                                   |
         +------------------------ plant / robot <---------------------------+

One ``Vehicle`` (kinematic bicycle, RK4) is built once and given to both.
"""

from adverbnav.control.mhe import Estimate, Mhe, MheSettings
from adverbnav.control.mpc import Mpc, MpcSettings, MpcSolution, MpcWeights, StageData
from adverbnav.control.vehicle import Vehicle, VehicleParams

__all__ = [
    "Estimate",
    "Mhe",
    "MheSettings",
    "Mpc",
    "MpcSettings",
    "MpcSolution",
    "MpcWeights",
    "StageData",
    "Vehicle",
    "VehicleParams",
]
