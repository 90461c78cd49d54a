"""Task wrench clusters (TWC, paper eq. 7): recordings to disturbance distributions.

* :class:`TaskWrenchCluster` holds disturbance wrenches (N and N*m, object frame, torques about
  the COM) with times, weights, demonstration labels and metadata; CSV/NPZ/JSON files.
* :mod:`~taskwrench.twc.frames`: wrench adjoint, units, gravity and the non-contact wrench w_n.
* :func:`ft_to_twc`: a 6-axis F/T sensor log to a TWC (frame, tare, units, gravity); raw counts
  through a :class:`Calibration` (:func:`read_calibration`, :func:`scale_calibration`).
* :mod:`~taskwrench.twc.analysis`: Q-Q against uniform / normal / another cluster and the
  statistics beside it (section 2.3).
* :mod:`~taskwrench.twc.files`: CSV (+ JSON sidecar) and NPZ files, written atomically.
* :func:`read_ft_log`: F/T logs as loggers write them (header spellings, units, interleaved
  pose rows, a sample rate); :func:`read_wrench_bag`: ROS 1 and ROS 2 bags (``rosbags``).
* :mod:`~taskwrench.twc.resample`: resampling that keeps coverage (stratified by default, or
  a Gaussian KDE) and its faithfulness (2.3.2, 3.1).
* :mod:`~taskwrench.twc.plotting`: PNG figures like the paper's Figs. 5, 6, 10-12 and 14.
"""

from taskwrench.twc.analysis import (
    QQ,
    anderson_darling,
    compare_clusters,
    compare_to_model,
    distribution_table,
    energy_distance,
    fit_model,
    qq,
    qq_two_sample,
)
from taskwrench.twc.calibration import Calibration, read_calibration, scale_calibration
from taskwrench.twc.cluster import (
    COMPONENTS,
    TaskWrenchCluster,
    TWCMetadata,
    concatenate,
    load_twc,
)
from taskwrench.twc.files import save_twc, sidecar_path
from taskwrench.twc.frames import (
    FORCE_UNITS,
    STANDARD_GRAVITY,
    TORQUE_UNITS,
    angular_velocity_from_orientations,
    check_rotation,
    convert_units,
    gravity_wrench,
    invert_pose,
    noncontact_wrench,
    shift_reference,
    transform_wrenches,
    wrench_from_contact_forces,
)
from taskwrench.twc.ftlog import ft_to_twc, read_ft_log
from taskwrench.twc.resample import (
    WrenchKDE,
    density_weights,
    faithfulness,
    reference_grasps,
    resample,
    stratified_subsample,
    subsample,
    subsample_noise,
)
from taskwrench.twc.rosbag import read_wrench_bag

__all__ = [
    "COMPONENTS",
    "Calibration",
    "FORCE_UNITS",
    "QQ",
    "STANDARD_GRAVITY",
    "TORQUE_UNITS",
    "TWCMetadata",
    "TaskWrenchCluster",
    "WrenchKDE",
    "anderson_darling",
    "angular_velocity_from_orientations",
    "check_rotation",
    "compare_clusters",
    "compare_to_model",
    "concatenate",
    "convert_units",
    "density_weights",
    "distribution_table",
    "energy_distance",
    "faithfulness",
    "fit_model",
    "ft_to_twc",
    "gravity_wrench",
    "invert_pose",
    "load_twc",
    "noncontact_wrench",
    "qq",
    "qq_two_sample",
    "read_calibration",
    "read_ft_log",
    "read_wrench_bag",
    "reference_grasps",
    "resample",
    "save_twc",
    "scale_calibration",
    "shift_reference",
    "sidecar_path",
    "stratified_subsample",
    "subsample",
    "subsample_noise",
    "transform_wrenches",
    "wrench_from_contact_forces",
]
