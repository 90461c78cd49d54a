"""taskwrench: task-oriented robot grasp planning by task coverage (Lin & Sun, IJRR 2015).

The native core (``taskwrench._core``) builds grasp wrench spaces with Qhull and measures how much
of a task's disturbance distribution a grasp covers. Conventions (units, signs, torque scale, the
gauge) are those of DESIGN.md: SI units, wrenches ``[fx, fy, fz, tx, ty, tz]`` in the object
frame, inward contact normals, and task wrenches stored as *disturbances*: a grasp covers ``w`` at
scale ``k`` when ``-w`` lies in ``k * UGWS``.

Quick tour::

    import numpy as np, taskwrench as tw
    contacts = tw.Contacts(points, normals, friction=1.0)
    gws = tw.GraspWrenchSpace(contacts, center=com)
    gws.force_closure, gws.epsilon, gws.volume
    k0 = tw.select_k(disturbances, f_max=20.0)          # eq. 10
    gws.coverage(disturbances, k0)                      # Q(G), eq. 9
    gws.coverage_curve(disturbances, np.linspace(0.1, 10, 50))
    tw.evaluate_grasps([c1, c2, ...], disturbances, k0)  # many grasps over threads
    twc = tw.load_twc("task.csv")                        # task wrench clusters (taskwrench.twc)
"""

from taskwrench._core import (
    Cancelled,
    Contacts,
    Disturbances,
    GraspWrenchSpace,
    QhullError,
    TaskwrenchError,
    __version__,
    default_torque_scale,
    gauge_kernel_variant,
    primitive_wrenches,
    select_k,
)
from taskwrench.coverage import evaluate_grasps, q_k_curve
from taskwrench.twc import TaskWrenchCluster, TWCMetadata, load_twc

__all__ = [
    "Cancelled",
    "Contacts",
    "Disturbances",
    "GraspWrenchSpace",
    "QhullError",
    "TWCMetadata",
    "TaskWrenchCluster",
    "TaskwrenchError",
    "__version__",
    "default_torque_scale",
    "evaluate_grasps",
    "gauge_kernel_variant",
    "load_twc",
    "primitive_wrenches",
    "q_k_curve",
    "select_k",
]
