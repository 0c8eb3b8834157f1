"""Type stubs of the legsight extension module (the functions re-exported by ``legsight``)."""

# A stub states each function's signature in full, so the functions that take the same
# keywords (robot, camera, sigma_px, points, k_sigma) repeat those lines.

import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

RobotLike = Union[str, "os.PathLike[str]", Mapping[str, Any], None]
LegsLike = Union[str, Sequence[int], npt.ArrayLike]
PoseLike = Union[str, Sequence[float], npt.ArrayLike]
AxisLike = Union[str, Tuple[float, float, int]]
CameraLike = Union[str, "os.PathLike[str]", Mapping[str, Any], None]

def fk(
    legs: LegsLike,
    pose: Optional[PoseLike] = None,
    directions: Optional[Union[str, npt.ArrayLike]] = None,
    robot: RobotLike = "deltalab",
    certify: bool = False,
    limbs: Optional[Union[str, npt.ArrayLike]] = None,
    camera: CameraLike = None,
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
    limbs : instead of ``pose`` or ``directions``: the observed limbs, the two pixel lines
        ``a u + b v + c = 0`` of each leg (any scale and sign) in the order of ``legs``,
        ``"a,b,c;a,b,c|a,b,c;a,b,c|a,b,c;a,b,c"`` or a (3, 2, 3) array, rebuilt into
        directions by the camera (docs/camera.md).
    camera : ``"deltalab"``, a camera file path or a dict of its keys: rebuilds ``limbs``;
        with ``pose``, the legs are observed through it (its noiseless limbs at the pose,
        rebuilt). Default for ``limbs``: the camera table of the robot file, else the DeltaLab
        camera for the DeltaLab robot.

    Returns
    -------
    dict with keys ``id`` (None), ``legs``, ``n_real``, ``complete`` (None unless certified),
    ``solutions`` (list of dicts: ``t`` (3, 2) ``[re, im]`` of the leg-length unknowns,
    ``real``, ``physical``, ``position`` (3,) or None, ``quaternion`` (4,) ``w >= 0`` or None,
    ``residual``, ``certified``, ``rcond``), ``at_infinity``, ``clustered``.

    Raises
    ------
    ValueError : an unknown or repeated leg, not three legs, a bad pose, direction, limb line,
        camera or robot, ``camera`` with ``directions``, or not exactly one of ``pose``,
        ``directions`` and ``limbs``.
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
    camera: CameraLike = None,
    sigma_px: Optional[float] = None,
    points: Optional[int] = None,
    k_sigma: Optional[float] = None,
) -> Dict[str, Any]:
    """Maximal pose errors (eq. 15) at one pose for 3 to 6 observed legs.

    The document of ``legsight accuracy --json``: each observed direction lies within a cone
    of half angle ``phi_deg`` (degrees) about its true value, or with ``camera`` within the
    k-sigma ellipse of its direction covariance through the camera (docs/camera.md).

    Parameters
    ----------
    legs : 3 to 6 observed legs. pose : the pose.
    phi_deg : observation cone half angle (degrees), without ``camera``.
    robot : ``"deltalab"``, a robot file path or a dict of its keys.
    camera : ``"deltalab"``, a camera file path or a dict of its keys.
    sigma_px : edge noise (px, default 0.1), points : edge points per limb (default 50),
        k_sigma : ``k`` of the k-sigma ellipses (default 3); with ``camera`` only.

    Returns
    -------
    dict with keys ``max_position_error_m``, ``max_orientation_error_rad`` (the true maxima,
    first order), ``bound_position_m``, ``bound_orientation_rad`` (guaranteed bounds),
    ``singularity_distance``, ``singular``, ``near_singular``, ``min_leg_length_m``,
    ``legs``, ``phi_deg`` (None with ``camera``). Errors are None at a Type 2 singularity
    (unbounded). With ``camera`` also ``position_std_m``, ``orientation_std_rad`` (1-sigma
    spreads of the controller), ``weighted_position_std_m``,
    ``weighted_orientation_std_rad`` (of the weighted controller, 4 to 6 legs, else None),
    ``observable``, ``kappa_max``, ``camera_legs`` (dicts ``leg``, ``observable``, ``kappa``,
    ``sigma_in_image_rad``, ``sigma_depth_rad``), ``k_sigma``, ``sigma_px``, ``points``.

    Raises
    ------
    ValueError : a bad leg set, pose, robot, ``phi_deg``, camera or camera setting.
    """

def accuracy_map(
    legs: LegsLike,
    z: Optional[float] = None,
    x: Optional[AxisLike] = None,
    y: Optional[AxisLike] = None,
    orientation: Optional[Union[str, Sequence[float]]] = None,
    phi_deg: float = 0.01,
    csv: Optional[Union[str, "os.PathLike[str]"]] = None,
    robot: RobotLike = "deltalab",
    camera: CameraLike = None,
    sigma_px: Optional[float] = None,
    points: Optional[int] = None,
    k_sigma: Optional[float] = None,
    over: str = "platform",
    pose: Optional[PoseLike] = None,
    eye_z: Optional[float] = None,
    target: Optional[Union[str, Sequence[float]]] = None,
) -> Dict[str, Any]:
    """The accuracy map (eq. 15) over an (x, y) grid at height ``z`` (Fig. 4), through the cones
    or through a camera, over the platform or over the camera's eye.

    The document of ``legsight map --json`` (``map --camera --json`` with ``camera``) and the
    grids. Computed on all cores with the GIL released.

    Parameters
    ----------
    legs : 3 to 6 observed legs.
    z : height of the platform origin (m); required unless ``over="camera"``.
    x, y : grid axes ``"min:max:n"`` or ``(min, max, n)`` (n values, ends included; default
        ``"-0.15:0.15:101"``, with ``over="camera"`` ``"-2:2:41"``).
    orientation : fixed platform orientation ``"qw,qx,qy,qz"`` or 4 numbers (default
        identity).
    phi_deg : observation cone half angle (degrees), without ``camera``.
    csv : also write the grid as CSV here (columns ``x,y,max_position_error_m,
        max_orientation_error_rad,singularity_distance``, with ``camera`` also
        ``position_std_m,kappa_max,observable``).
    robot : ``"deltalab"``, a robot file path or a dict.
    camera : ``"deltalab"``, a camera file path or a dict: each leg's error region is the
        k-sigma ellipse of its direction covariance through the camera (docs/camera.md).
    sigma_px : edge noise (px, default 0.1), points : edge points per limb (default 50),
        k_sigma : ``k`` of the k-sigma ellipses (default 3); with ``camera`` only.
    over : ``"platform"`` (the platform origin moves over the grid) or ``"camera"`` (the
        camera's eye moves, the platform at ``pose``; with ``camera`` only).
    pose : the platform pose of ``over="camera"``.
    eye_z : height of the eye for ``over="camera"`` (m; default the camera's own).
    target : the point the camera looks at for ``over="camera"``, ``"x,y,z"`` or 3 numbers
        (default the centre of the six legs' midpoints at ``pose``).

    Returns
    -------
    dict with keys ``legs``, ``z``, ``phi_deg``, ``nx``, ``ny``, ``points``,
    ``min_max_position_error_m``, ``max_max_position_error_m``, ``singular_points``,
    ``undefined_points``, ``locus_cells``, ``csv``, ``png`` (always None: draw with
    matplotlib), and ``grid``: ``x`` (nx,), ``y`` (ny,), and (ny, nx) arrays
    ``max_position_error_m``, ``max_orientation_error_rad`` (inf at a Type 2 singularity,
    NaN where the legs are undefined), ``singularity_distance``, ``det_sign`` (sign of
    det H for three legs, else 0) and ``locus`` (bool: on the singularity locus).
    With ``camera`` the keys of ``map --camera --json``: ``legs``, ``over``, ``z``,
    ``pose`` (7,), ``eye_z``, ``target`` (3,) (None when not used), ``k_sigma``,
    ``sigma_px``, ``points_per_limb``, ``nx``, ``ny``, ``points``,
    ``min_max_position_error_m``, ``max_max_position_error_m`` (over observable points),
    ``best`` (dict ``x``, ``y``, ``max_position_error_m``, ``position_std_m``,
    ``kappa_max`` of the smallest error, or None), ``unobservable_points``,
    ``large_kappa_points``, ``large_kappa``, ``singular_points``, ``undefined_points``,
    ``locus_cells`` (None over the camera), ``csv``, ``png``; ``grid`` then also has
    ``position_std_m``, ``kappa_max`` and ``observable`` (bool) (errors inf where a leg is
    not observable, NaN where the scene cannot be built), ``x``, ``y`` those of the eye over
    the camera, and ``locus`` only over the platform.

    Raises
    ------
    ValueError : a bad leg set, axis, orientation, ``z``, ``phi_deg``, robot, CSV path,
    camera, camera setting, ``over``, ``pose``, ``eye_z`` or ``target``.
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
    legs: Optional[LegsLike] = None,
    from_: Optional[PoseLike] = None,
    to: Optional[PoseLike] = None,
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
    trajectory: bool = False,
    duration: Optional[float] = None,
    via: Optional[Union[PoseLike, Sequence[PoseLike]]] = None,
    plan: Optional[Union[str, "os.PathLike[str]", Mapping[str, Any]]] = None,
    camera: CameraLike = None,
    sigma_px: Optional[float] = None,
    points: Optional[int] = None,
    weighted: bool = False,
) -> Dict[str, Any]:
    """Visual-servo simulation of the real robot under leg observation: to a set-point, along a
    trajectory (``trajectory=True``) or along a plan (``plan=``), docs/trajectory.md.

    The document of ``legsight simulate --json`` and the time series.

    Parameters
    ----------
    legs : 3 to 6 observed legs (not with ``plan``, which chooses them).
    from_, to : start and desired poses (with ``plan``: optional, must match the plan's).
    lam : controller gain (1/s). dt : control period and integration step (s).
    t_end : simulated duration (s). noise_deg : half angle of the leg-direction noise cone
        (degrees). seed : seed of the noise generator.
    joint_map : ``"base"`` (eq. 5) or ``"centre"`` (eq. 4).
    ignore_leg_range : keep going when a leg leaves the robot's leg range.
    record_every : record one sample every this many steps (0: first and last only).
    csv : also write the time series as CSV here.
    robot : ``"deltalab"``, a robot file path or a dict of its keys.
    trajectory : track the quintic pose trajectory from ``from_`` through ``via`` to ``to``
        instead of servoing to the set-point ``to``.
    duration : duration (s) of the trajectory (default 2; with ``plan``: optional, must
        match). via : waypoints of the trajectory, one pose or a sequence of poses.
    plan : execute a plan, switching the observed legs at its instants: the dict ``plan``
        returns or a plan file path (the JSON of ``legsight plan --json``).
    camera : measure the directions from the noisy limbs of this camera (``"deltalab"``, a
        camera file path or a dict of its keys) instead of the noise cone; sigma_px : its
        edge noise (px, default 0.1); points : edge points per limb (default 50).
    weighted : with ``camera``, weight the control law by the camera's direction covariances
        (docs/camera.md; with three legs the law is the same).

    Returns
    -------
    dict with keys ``legs``, ``joint_map``, ``verdict`` (``converged_to_goal``,
    ``converged_elsewhere``, ``not_converged``, ``diverged``, ``left_leg_range``,
    ``unobservable``), ``verdict_detail``, ``final_position`` (3,), ``final_quaternion`` (4,),
    ``final_leg_errors`` (6,) (``e_n^T e_n``), ``final_position_error_m``,
    ``final_orientation_error_rad``, ``t_final``, ``steps``, ``leg_range_exit`` (dict ``t``,
    ``leg``, ``length_m``, or None), ``min_rcond``, ``weighted``, ``figures`` (empty), and
    ``series``: ``t`` (n,), ``position`` (n, 3), ``quaternion`` (n, 4), ``leg_errors``,
    ``joint_rates``, ``lengths`` (n, 6), ``position_error_m``, ``orientation_error_rad``
    (n,). Along a trajectory also ``max_tracking_error_m`` and, in ``series``,
    ``tracking_error_m``, ``tracking_orientation_error_rad`` (n,), ``segment`` int (n,) and
    ``schedule`` (dicts ``t``, ``legs``); along a plan also ``switches`` (dicts ``t``,
    ``from_legs``, ``to_legs``, ``rate_jump_m_s``, ``law_difference_m_s``); with ``camera``
    also ``sigma_px``, ``points`` and ``unobservable`` (dict ``t``, ``leg``, ``reason`` when
    the camera lost an observed leg and the run stopped, verdict ``unobservable``; else None).

    Raises
    ------
    ValueError : a bad leg set, pose, waypoint, gain, step, duration, noise, joint map, robot,
        plan or CSV path; a missing ``legs``, ``from_`` or ``to``; ``via`` or ``duration``
        without ``trajectory``; ``legs`` or ``via`` with ``plan``; a bad camera or camera
        setting, ``camera`` with ``noise_deg``, or ``weighted`` without ``camera``.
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
    camera: CameraLike = None,
    sigma_px: Optional[float] = None,
    points: Optional[int] = None,
    k_sigma: Optional[float] = None,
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
    robot : ``"deltalab"``, a robot file path or a dict of its keys.
    camera : rank by the accuracy at the goal through this camera (``"deltalab"``, a camera
        file path or a dict of its keys); a set whose leg the camera loses along the path is
        not feasible. sigma_px, points, k_sigma : its error model, as in ``accuracy``.

    Returns
    -------
    dict with keys ``from``, ``to`` (7,) ``[x, y, z, qw, qx, qy, qz]``, ``path``, ``sets``
    (list of dicts: ``legs``, ``feasible``, ``reason``, ``goal_max_position_error_m``,
    ``goal_max_orientation_error_rad``, ``min_singularity_distance``,
    ``within_leg_range``, ``simulated`` (None unless ``simulate``), ``n_real_start``,
    ``n_real_goal``, ``start_branch_end_pose`` (7,) or None; with ``camera`` also the camera
    keys of ``accuracy`` at the goal and ``lost_leg``: dict ``leg``, ``s``, ``pose`` (7,) of
    the first place along the path where an observed leg is lost, or None).

    Raises
    ------
    ValueError : a bad pose, size, path, ``lam``, ``phi_deg``, robot, camera or camera
        setting.
    """

def observe(
    pose: PoseLike,
    camera: CameraLike = None,
    sigma_px: float = 0.1,
    points: int = 50,
    robot: RobotLike = "deltalab",
) -> Dict[str, Any]:
    """The legs as a camera sees them at one pose (docs/camera.md).

    The document of ``legsight observe --json`` and the per-leg figures as arrays.

    Parameters
    ----------
    pose : the platform pose, ``"x,y,z[,qw,qx,qy,qz]"`` or 3 or 7 numbers.
    camera : ``"deltalab"``, a camera file path (TOML or JSON) or a dict of its keys; default:
        the camera table of the robot file, else the DeltaLab camera for the DeltaLab robot.
    sigma_px : edge noise of each edge point across its limb (px).
    points : edge points per limb.
    robot : ``"deltalab"``, a robot file path or a dict of its keys.

    Returns
    -------
    dict with keys ``legs`` (six dicts: ``leg``, ``observable``, ``visible_fraction``,
    ``distance_m``, ``kappa``, ``direction`` (3,) or None, ``limbs`` (two dicts: ``normal``
    (3,), ``line_px`` (3,) ``[a, b, c]`` or None, ``rho``, ``theta``, ``segment_px`` (2, 2) or
    None, ``visible_segments_px`` (k, 2, 2), ``visible_length_px``, ``hidden_by``),
    ``sigma_in_image_rad``, ``sigma_depth_rad``, ``covariance`` (3, 3) or None),
    ``n_observable``, ``position`` (3,), ``quaternion`` (4,), ``sigma_px``, ``points``,
    ``camera`` (dict ``width``, ``height``, ``fx``, ``fy``, ``cx``, ``cy``, ``position``,
    ``quaternion``, ``leg_radii`` (6,), ``visible_extent`` (2,), ``min_segment_px``), and
    ``leg_arrays``: ``observable`` bool (6,), ``visible_fraction``, ``distance_m``, ``kappa``,
    ``sigma_in_image_rad``, ``sigma_depth_rad`` (6,), ``direction`` (6, 3), ``line_px``
    (6, 2, 3), ``covariance`` (6, 3, 3) (NaN where the document has None).

    Raises
    ------
    ValueError : a bad pose (or one outside the robot's reach), camera, edge noise or robot.
    """

def plan(
    from_: PoseLike,
    to: PoseLike,
    via: Optional[Union[PoseLike, Sequence[PoseLike]]] = None,
    duration: float = 2.0,
    sizes: Union[str, int, Sequence[int], None] = 3,
    min_singularity: float = 1e-2,
    min_separation: float = 0.02,
    samples: int = 200,
    phi_deg: float = 0.01,
    robot: RobotLike = "deltalab",
    camera: CameraLike = None,
) -> Dict[str, Any]:
    """Which legs to observe along a trajectory, and where to switch (docs/trajectory.md).

    The document of ``legsight plan --json`` and the schedule as arrays. The returned dict is
    itself a ``plan=`` argument of ``simulate``.

    Parameters
    ----------
    from_, to : start and goal poses.
    via : waypoints between them, in order: one pose, or a sequence of poses (an (k, 3) or
        (k, 7) array).
    duration : duration of the trajectory (s).
    sizes : leg-set sizes to consider (3 to 6), ``3``, ``"3,4"`` or ``[3, 4]``.
    min_singularity : smallest singularity distance allowed, in (0, 1).
    min_separation : smallest distance (m) from the actual pose to another real solution.
    samples : sampling intervals along the trajectory.
    phi_deg : observation cone half angle (degrees) of the accuracy figures.
    robot : ``"deltalab"``, a robot file path or a dict of its keys.
    camera : observe only the legs this camera sees at each instant (``"deltalab"``, a camera
        file path or a dict of its keys); without it every leg is observable.

    Returns
    -------
    dict with keys ``feasible``, ``reason`` (None when feasible), ``segments`` (list of
    dicts: ``s_start``, ``s_end``, ``t_start``, ``t_end``, ``legs``,
    ``min_singularity_distance``, ``min_separation`` (None: no other real solution),
    ``max_position_error_m``), ``switches``, ``from``, ``to`` (7,), ``via`` (k, 7),
    ``duration``, and ``schedule``: the planned set at every sample, ``s``, ``t`` (m,),
    ``segment`` int (m,) (index into ``segments``), ``singularity_distance``, ``separation``
    (inf: no other real solution), ``max_position_error_m`` (m,) (empty when infeasible).

    Raises
    ------
    ValueError : a bad pose, waypoint, duration, size, setting, ``phi_deg``, robot or camera.
    """

def gsfk(
    lengths: Optional[Union[str, Sequence[float], npt.ArrayLike]] = None,
    pose: Optional[PoseLike] = None,
    robot: RobotLike = "deltalab",
    certify: bool = False,
) -> Dict[str, Any]:
    """All assembly modes of the Gough-Stewart platform for six leg lengths (docs/gs.md).

    The document of ``legsight gsfk --json`` and the solutions as arrays.

    Parameters
    ----------
    lengths : the six leg lengths (m), ``"l1,l2,l3,l4,l5,l6"`` or 6 numbers.
    pose : instead of ``lengths``: solve for the leg lengths the robot has at this pose
        (then the pose is one of the real solutions).
    robot : ``"deltalab"``, a robot file path (TOML or JSON) or a dict of its keys.
    certify : prove each solution with a Krawczyk certificate (and its realness) and the set
        complete (40 disjoint certified solutions).

    Returns
    -------
    dict with keys ``id`` (None), ``lengths`` (6,), ``n_solutions``, ``n_real``,
    ``complete`` (None unless certified), ``singular`` (why an architecturally singular
    platform was not solved, or None), ``attempts``, ``at_infinity``, ``solutions`` (list of
    dicts, real first: ``real``, ``position`` (3,) or None, ``quaternion`` (4,) ``w >= 0`` or
    None, ``position_complex`` (3, 2) ``[re, im]`` or None, ``residual``, ``certified``), and
    ``solution_arrays``: ``real`` bool (k,), ``position`` (k, 3) and ``quaternion`` (k, 4)
    (NaN where not real), ``position_complex`` complex (k, 3) (NaN where None),
    ``residual`` (k,).

    Raises
    ------
    ValueError : lengths that are not six finite positive numbers, a bad pose or robot, or
        not exactly one of ``lengths`` and ``pose``.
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
