"""Type stubs of the legsight extension module (the functions re-exported by ``legsight``)."""

import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

RobotLike = Union[str, "os.PathLike[str]", Mapping[str, Any], None]
LegsLike = Union[str, Sequence[int], npt.ArrayLike]
PoseLike = Union[str, Sequence[float], npt.ArrayLike]
AxisLike = Union[str, Tuple[float, float, int]]

def fk(
    legs: LegsLike,
    pose: Optional[PoseLike] = None,
    directions: Optional[Union[str, npt.ArrayLike]] = None,
    robot: RobotLike = "deltalab",
    certify: bool = False,
) -> Dict[str, Any]:
    """All assembly modes of the hidden 3-UPS robot of three observed legs (eq. 14).

    The document of ``legsight fk --json``.

    Parameters
    ----------
    legs : three 1-based legs, ``"1,2,4"`` or ``[1, 2, 4]``.
    pose : the pose at which the legs are observed, ``"x,y,z[,qw,qx,qy,qz]"`` or 3 or 7
        numbers (m, unit quaternion scalar first).
    directions : instead of ``pose``: the three observed unit directions, one row per leg in
        the order of ``legs``, ``"ux,uy,uz;ux,uy,uz;ux,uy,uz"`` or a (3, 3) array.
    robot : ``"deltalab"``, a robot file path (TOML or JSON) or a dict of its keys.
    certify : prove each solution with an interval (Krawczyk) certificate and the solution
        set complete.

    Returns
    -------
    dict with keys ``id`` (None), ``legs``, ``n_real``, ``complete`` (None unless certified),
    ``solutions`` (list of dicts: ``t`` (3, 2) ``[re, im]`` of the leg-length unknowns,
    ``real``, ``physical``, ``position`` (3,) or None, ``quaternion`` (4,) ``w >= 0`` or None,
    ``residual``, ``certified``, ``rcond``), ``at_infinity``, ``clustered``.

    Raises
    ------
    ValueError : an unknown or repeated leg, not three legs, a bad pose or direction, a bad
        robot, or neither or both of ``pose`` and ``directions``.
    """

def fk_batch(
    legs: LegsLike,
    directions: npt.ArrayLike,
    robot: RobotLike = "deltalab",
    certify: bool = False,
    errors: str = "raise",
) -> Dict[str, Any]:
    """The hidden-robot forward geometry (eq. 14) of n observations at once, in parallel.

    The solves run on all cores with the GIL released; the results are numpy arrays, one row
    per instance, 8 solution slots per instance in the order of ``fk`` (unused slots NaN).

    Parameters
    ----------
    legs : one triple for every instance (``"1,2,4"``, ``[1, 2, 4]``) or an (n, 3) array of
        1-based triples, one per instance.
    directions : (n, 3, 3) array: per instance, the unit direction of each observed leg in
        the order of its legs (x, y, z last).
    robot : ``"deltalab"``, a robot file path or a dict (one robot for all instances).
    certify : also prove each solution and each instance's solution set (``certified``,
        ``complete``).
    errors : ``"raise"`` (a refused instance raises ValueError ``instance i: ...``, the first
        one in index order) or ``"nan"`` (refused instances get ``n_real = -1`` and NaN rows;
        their messages are in ``errors``).

    Returns
    -------
    dict of arrays: ``legs`` int (n, 3); ``t`` complex (n, 8, 3); ``real``, ``physical`` bool
    (n, 8); ``position`` (n, 8, 3) and ``quaternion`` (n, 8, 4), NaN where not real;
    ``residual``, ``rcond`` (n, 8); ``n_real``, ``at_infinity`` int (n,); ``clustered`` bool
    (n,); ``certified`` bool (n, 8) and ``complete`` bool (n,), or None without ``certify``;
    ``errors`` dict {instance index: message}.

    Raises
    ------
    ValueError : a wrong shape, a bad robot, or (``errors="raise"``) a refused instance.
    """

def accuracy(
    legs: LegsLike,
    pose: PoseLike,
    phi_deg: float = 0.01,
    robot: RobotLike = "deltalab",
) -> Dict[str, Any]:
    """Maximal pose errors (eq. 15) at one pose for 3 to 6 observed legs.

    The document of ``legsight accuracy --json``: each observed direction lies within a cone
    of half angle ``phi_deg`` (degrees) about its true value.

    Returns
    -------
    dict with keys ``max_position_error_m``, ``max_orientation_error_rad`` (the true maxima,
    first order), ``bound_position_m``, ``bound_orientation_rad`` (guaranteed bounds),
    ``singularity_distance``, ``singular``, ``near_singular``, ``min_leg_length_m``,
    ``legs``, ``phi_deg``. Errors are None at a Type 2 singularity (unbounded).

    Raises
    ------
    ValueError : a bad leg set, pose, robot or ``phi_deg``.
    """

def accuracy_map(
    legs: LegsLike,
    z: float,
    x: AxisLike = "-0.15:0.15:101",
    y: AxisLike = "-0.15:0.15:101",
    orientation: Optional[Union[str, Sequence[float]]] = None,
    phi_deg: float = 0.01,
    csv: Optional[Union[str, "os.PathLike[str]"]] = None,
    robot: RobotLike = "deltalab",
) -> Dict[str, Any]:
    """The accuracy map (eq. 15) over an (x, y) grid at height ``z`` (Fig. 4).

    The document of ``legsight map --json`` and the grids. Computed on all cores with the
    GIL released.

    Parameters
    ----------
    legs : 3 to 6 observed legs.
    z : height of the platform origin (m).
    x, y : grid axes ``"min:max:n"`` or ``(min, max, n)`` (n values, ends included).
    orientation : fixed platform orientation ``"qw,qx,qy,qz"`` or 4 numbers (default
        identity).
    phi_deg : observation cone half angle (degrees).
    csv : also write the grid as CSV here (columns ``x,y,max_position_error_m,
        max_orientation_error_rad,singularity_distance``).
    robot : ``"deltalab"``, a robot file path or a dict.

    Returns
    -------
    dict with keys ``legs``, ``z``, ``phi_deg``, ``nx``, ``ny``, ``points``,
    ``min_max_position_error_m``, ``max_max_position_error_m``, ``singular_points``,
    ``undefined_points``, ``locus_cells``, ``csv``, ``png`` (always None: draw with
    matplotlib), and ``grid``: ``x`` (nx,), ``y`` (ny,), and (ny, nx) arrays
    ``max_position_error_m``, ``max_orientation_error_rad`` (inf at a Type 2 singularity,
    NaN where the legs are undefined), ``singularity_distance``, ``det_sign`` (sign of
    det H for three legs, else 0) and ``locus`` (bool: on the singularity locus).

    Raises
    ------
    ValueError : a bad leg set, axis, orientation, ``z``, ``phi_deg``, robot or CSV path.
    """

def track(
    legs: LegsLike,
    from_: PoseLike,
    to: PoseLike,
    path: str = "servo",
    lam: float = 5.0,
    robot: RobotLike = "deltalab",
) -> Dict[str, Any]:
    """The 8 assembly modes of the hidden robot followed along a motion (continuation).

    The document of ``legsight track --json`` and the branches as arrays.

    Parameters
    ----------
    legs : three observed legs.
    from_, to : start and desired poses.
    path : ``"servo"`` (the path of the ideal controller, gain ``lam`` in 1/s) or
        ``"pose-line"`` (the straight pose line).

    Returns
    -------
    dict with keys ``legs``, ``path``, ``branches`` (list of dicts: ``start``, ``end``
    (3, 2) ``[re, im]`` or None, ``end_index``, ``start_real``, ``stayed_real``,
    ``end_real``, ``collision_s``, ``lost_s``), ``start_branch``,
    ``start_branch_end_position``, ``start_branch_end_quaternion`` (None unless that branch
    ended real), ``reaches_goal``, ``destination`` (``goal``, ``other_assembly_mode`` or
    ``singularity``), ``start_branch_collision_s``, ``start_branch_collision_time``,
    ``collisions``, ``agrees_with_end_solve``, ``steps``, ``rejected_steps``, and
    ``branch_arrays``: ``start``, ``end`` complex (nb, 3) (NaN where lost), ``end_index``
    int (nb,) (-1 where lost), ``collision_s``, ``lost_s`` (nb,) (NaN where none),
    ``start_real``, ``stayed_real``, ``end_real`` bool (nb,).

    Raises
    ------
    ValueError : a bad leg set (not three legs), pose, path, ``lam`` or robot, or a motion
        that cannot be followed.
    """

def simulate(
    legs: LegsLike,
    from_: PoseLike,
    to: PoseLike,
    lam: float = 5.0,
    dt: float = 1e-3,
    t_end: float = 10.0,
    noise_deg: float = 0.0,
    seed: int = 0,
    joint_map: str = "base",
    ignore_leg_range: bool = False,
    record_every: int = 1,
    csv: Optional[Union[str, "os.PathLike[str]"]] = None,
    robot: RobotLike = "deltalab",
) -> Dict[str, Any]:
    """Visual-servo simulation of the real robot under leg observation.

    The document of ``legsight simulate --json`` and the time series.

    Parameters
    ----------
    legs : 3 to 6 observed legs.
    from_, to : start and desired poses.
    lam : controller gain (1/s). dt : control period and integration step (s).
    t_end : simulated duration (s). noise_deg : half angle of the leg-direction noise cone
        (degrees). seed : seed of the noise generator.
    joint_map : ``"base"`` (eq. 5) or ``"centre"`` (eq. 4).
    ignore_leg_range : keep going when a leg leaves the robot's leg range.
    record_every : record one sample every this many steps (0: first and last only).
    csv : also write the time series as CSV here.

    Returns
    -------
    dict with keys ``legs``, ``joint_map``, ``verdict`` (``converged_to_goal``,
    ``converged_elsewhere``, ``not_converged``, ``diverged``, ``left_leg_range``),
    ``verdict_detail``, ``final_position`` (3,), ``final_quaternion`` (4,),
    ``final_leg_errors`` (6,) (``e_n^T e_n``), ``final_position_error_m``,
    ``final_orientation_error_rad``, ``t_final``, ``steps``, ``leg_range_exit`` (dict ``t``,
    ``leg``, ``length_m``, or None), ``min_rcond``, ``figures`` (empty), and ``series``:
    ``t`` (n,), ``position`` (n, 3), ``quaternion`` (n, 4), ``leg_errors``,
    ``joint_rates``, ``lengths`` (n, 6), ``position_error_m``, ``orientation_error_rad``
    (n,).

    Raises
    ------
    ValueError : a bad leg set, pose, gain, step, duration, noise, joint map, robot or CSV
        path.
    """

def select(
    from_: PoseLike,
    to: PoseLike,
    sizes: Union[str, int, Sequence[int], None] = 3,
    path: str = "servo",
    lam: float = 5.0,
    phi_deg: float = 0.01,
    simulate: bool = False,
    robot: RobotLike = "deltalab",
) -> Dict[str, Any]:
    """Leg-set selection for a motion (the paper's Section IV.B).

    The document of ``legsight select --json``: every leg set of the sizes ``sizes``, feasible
    sets first, best accuracy first. ``feasible`` is the assembly-mode test along ``path``
    alone; leg range and singularity margin are reported beside it.

    Parameters
    ----------
    from_, to : start and desired poses.
    sizes : leg-set sizes to consider (3 to 6), ``3``, ``"3,4"`` or ``[3, 6]``.
    path : ``"servo"`` or ``"pose-line"``, the path of the assembly-mode test; ``lam`` is the
        gain of the servo path and of the simulations.
    phi_deg : observation cone half angle (degrees) for the accuracy at the goal.
    simulate : confirm every set by a 10 s simulation at 1 kHz (leg range reported, not
        stopping the run).

    Returns
    -------
    dict with keys ``from``, ``to`` (7,) ``[x, y, z, qw, qx, qy, qz]``, ``path``, ``sets``
    (list of dicts: ``legs``, ``feasible``, ``reason``, ``goal_max_position_error_m``,
    ``goal_max_orientation_error_rad``, ``min_singularity_distance``,
    ``within_leg_range``, ``simulated`` (None unless ``simulate``), ``n_real_start``,
    ``n_real_goal``, ``start_branch_end_pose`` (7,) or None).

    Raises
    ------
    ValueError : a bad pose, size, path, ``lam``, ``phi_deg`` or robot.
    """

def inverse(
    pose: Union[PoseLike, npt.ArrayLike], robot: RobotLike = "deltalab"
) -> Dict[str, np.ndarray]:
    """Inverse geometry (eqs. 1-2): leg directions and lengths at one pose or n poses.

    Parameters
    ----------
    pose : one pose (``"x,y,z[,qw,qx,qy,qz]"``, 3 or 7 numbers) or an (n, 3) or (n, 7)
        array of poses.

    Returns
    -------
    dict: ``directions`` (6, 3) or (n, 6, 3), the unit leg directions
    ``u_n = (B_n - A_n) / q_n`` of all six legs, and ``lengths`` (6,) or (n, 6).
    ``directions[..., [i-1, j-1, k-1], :]`` is the ``fk_batch`` input of legs i, j, k.

    Raises
    ------
    ValueError : a bad pose (``pose i: ...`` for row i) or robot, or a leg of zero length.
    """

def load_robot(robot: RobotLike = "deltalab") -> Dict[str, Any]:
    """The attachment points of a robot.

    Returns
    -------
    dict: ``base`` (6, 3) base points (base frame), ``platform`` (6, 3) platform points
    (platform frame), ``leg_range`` (2,) or None. The dict is itself a valid ``robot``.

    Raises
    ------
    ValueError : a missing, malformed or degenerate robot.
    """
