"""The presets: how each ecosystem writes rotations (SPEC §9, §18), one
table of records with the source of every setting, read by code that has no
case for any ecosystem. A field that is None is one the ecosystem does not
fix: quatcli's default (or a flag) decides it."""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Preset:
    """How one ecosystem writes rotations (SPEC §9). ``euler`` is a quatcli
    sequence (UPPER intrinsic, lower extrinsic); ``angle_order`` the order in
    which the three angles are written when it is not the sequence's own
    (Unity writes x, y, z of its z-x-y sequence). ``sources`` say where each
    setting comes from."""

    name: str
    summary: str
    scalar_last: bool | None = None
    euler: str | None = None
    angle_order: str | None = None
    degrees: bool | None = None
    passive: bool = False
    #: The axes, ``LETTERS`` or ``WORLD/BODY``; a camera preset's are its camera's (the body's) only.
    axes: str | None = None
    #: Writes rotation vectors (cv::Rodrigues, scipy's as_rotvec) in ``degrees``' unit.
    rotvec: bool = False
    #: Axis letters of the Euler angles written in [0, 360°) rather than (−180°, 180°] (a heading).
    wrap: str = ""
    #: Metres per unit of its positions (Unreal's centimetres: 0.01).
    length: float = 1.0
    #: What the ecosystem calls its three Euler angles, in written order (Unreal's pitch, yaw,
    #: roll): a column of that name is that angle, whatever its place in the row.
    angle_names: tuple[str, str, str] | None = None
    #: Each angle's sign against a right-handed turn, in sequence order (FRotator's "+--":
    #: its pitch and roll turn the other way); "" when all are "+".
    angle_signs: str = ""
    #: ``--to euler`` names its columns by ``angle_names`` (Unreal's pitch, yaw, roll).
    names_columns: bool = False
    #: The camera's axes only (``axes`` is the body's): the world is the other side's.
    camera: bool = False
    #: The unit of a time column that names none (OpenXR's XrTime ns).
    time_unit: str | None = None
    #: How 9 or 16 numbers of a matrix are laid out: "row" (r11, r12, …) or "column" (glTF, three.js, WebXR).
    matrix_order: str = "row"
    sources: tuple[tuple[str, str], ...] = field(default=())

    @property
    def quat_order(self) -> str | None:
        return None if self.scalar_last is None else ("x,y,z,w" if self.scalar_last else "w,x,y,z")

    @property
    def unit(self) -> str | None:
        return None if self.degrees is None else ("degrees" if self.degrees else "radians")

    def euler_text(self) -> str | None:
        if self.euler is None:
            return None
        kind = "intrinsic" if self.euler.isupper() else "extrinsic"
        written = f", written {','.join(self.angle_order)}" if self.angle_order else ""
        if self.names_columns and self.angle_names:
            written += f" ({', '.join(self.angle_names)})"
        negated = [(self.angle_names[(self.angle_order or self.euler).lower().index(c)] if self.angle_names else c)
                   for c, sign in zip(self.euler.lower(), self.angle_signs) if sign == "-"]
        signs = f", {' and '.join(negated)} negated" if negated else ""
        return f"{self.euler} {kind}{written}{signs}"

    def letter_of(self) -> dict[str, str] | None:
        """Each angle name's axis letter (``{"pitch": "y", …}``), or None."""
        if not self.angle_names or not self.euler:
            return None
        order = self.angle_order or self.euler
        return {n: order[i].lower() for i, n in enumerate(self.angle_names)}


PRESETS: tuple[Preset, ...] = (
    Preset("quatcli", "this tool's defaults", scalar_last=False, euler="ZYX", degrees=True, rotvec=True,
           angle_names=("yaw", "pitch", "roll"), sources=(
        ("all", "quatcli SPEC §1: Hamilton, w,x,y,z, ZYX intrinsic, degrees, active"),)),
    Preset("scipy", "scipy.spatial.transform.Rotation", scalar_last=True, degrees=False, rotvec=True, sources=(
        ("quaternion", "Rotation.from_quat: x,y,z,w unless scalar_first=True (docs.scipy.org …Rotation.from_quat)"),
        ("euler", "from_euler takes the sequence every call (UPPER intrinsic, lower extrinsic): none fixed"),
        ("unit", "radians unless degrees=True (…Rotation.from_euler)"),
        ("rotvec", "as_rotvec / from_rotvec: rotation vectors, radians unless degrees=True"),)),
    Preset("ros", "ROS / tf2, geometry_msgs", scalar_last=True, euler="xyz", degrees=False, axes="RFU/FLU",
           angle_names=("roll", "pitch", "yaw"), sources=(
        ("quaternion", "geometry_msgs/Quaternion fields x,y,z,w (docs.ros.org geometry_msgs/msg/Quaternion)"),
        ("euler", "REP 103: roll, pitch, yaw about fixed X, Y, Z; tf2 setRPY 'fixed axis RPY' "
                  "(ros/geometry2 tf2/LinearMath/Quaternion.h)"),
        ("unit", "REP 103: radians"),
        ("axes", "REP 103: body x forward, y left, z up (FLU); world x east, y north, z up (ENU = RFU), "
                 "as mavros converts PX4's NED/FRD (ftf_frame_conversions.cpp NED_ENU_Q, AIRCRAFT_BASELINK_Q). "
                 "From unity, the bridge's FLU world instead (see quatcli conventions unity ros)"),)),
    Preset("eigen", "Eigen::Quaternion", scalar_last=True, degrees=False, sources=(
        ("quaternion", "coeffs() stores and prints x,y,z,w; the constructor takes w,x,y,z (Eigen issue 2926)"),
        ("euler", "eulerAngles(a0,a1,a2) takes the axes every call (intrinsic): none fixed; "
                  "eulerAngles(2,1,0) is ZYX"),
        ("unit", "radians"),)),
    Preset("matlab", "MATLAB Robotics / UAV toolboxes", scalar_last=False, euler="ZYX", degrees=False,
           angle_names=("yaw", "pitch", "roll"), sources=(
        ("quaternion", "rotm2quat / quat2rotm use [w x y z] (mathworks.com/help/uav/ref/rotm2quat.html)"),
        ("euler", "eul2rotm default 'ZYX', intrinsic, premultiplied column vectors (…/robotics/ref/eul2rotm.html)"),
        ("unit", "radians (eul2rotm)"),)),
    Preset("aerospace", "MATLAB Aerospace Toolbox, 3-2-1 attitude", scalar_last=False, euler="ZYX", degrees=True,
           passive=True, axes="FRD", angle_names=("yaw", "pitch", "roll"), sources=(
               ("quaternion", "angle2quat returns w,x,y,z (mathworks.com/help/aerotbx/ug/angle2quat.html)"),
               ("euler", "angle2dcm default 'ZYX': yaw, pitch, roll, 'right-hand intrinsic passive' "
                         "(…/aerotbx/ug/angle2dcm.html)"),
               ("unit", "degrees, as attitudes are quoted (the toolbox's functions take radians: "
                        "use --radians beside the preset for them)"),
               ("matrix", "angle2dcm is passive: the DCM is eul2rotm's transpose (MATLAB Answers 1706540)"),
               ("axes", "body forward, right, down; NED world (MAVLink ATTITUDE_QUATERNION)"),)),
    Preset("px4", "PX4 autopilot, MAVLink", scalar_last=False, euler="ZYX", degrees=False, axes="FRD",
           angle_names=("yaw", "pitch", "roll"), sources=(
        ("quaternion", "VehicleAttitude q: Hamilton w,x,y,z, FRD body to NED earth (PX4 msg/VehicleAttitude.msg); "
                       "MAVLink ATTITUDE_QUATERNION q1..q4 = w,x,y,z"),
        ("euler", "3-2-1 (yaw, pitch, roll) Tait-Bryan, as PX4's matrix::Eulerf"),
        ("unit", "radians"),
        ("axes", "FRD body, NED world = FRD with F north (SPEC §9: FRD/FRD); to ros, mavros' ENU/FLU "
                 "(mavros ftf_frame_conversions.cpp NED_ENU_Q, AIRCRAFT_BASELINK_Q)"),)),
    Preset("unity", "Unity (left-handed)", scalar_last=True, euler="zxy", angle_order="xyz", degrees=True,
           axes="RUF", sources=(
               ("quaternion", "Quaternion(x, y, z, w) (docs.unity3d.com/ScriptReference/Quaternion-ctor.html)"),
               ("euler", "Quaternion.Euler(x, y, z): z, then x, then y, about the fixed axes "
                         "(docs.unity3d.com/ScriptReference/Quaternion.Euler.html; math.RotationOrder default ZXY "
                         "extrinsic)"),
               ("unit", "degrees (Quaternion.Euler)"),
               ("axes", "left-handed, x right, y up, z forward (ROS-TCP-Connector ROSGeometry.md); "
                        "to FLU: position (z, −x, y), quaternion (q.z, −q.x, q.y, −q.w) (CoordinateSpaces.cs)"),)),
    Preset("unreal", "Unreal Engine (left-handed)", scalar_last=True, euler="ZYX", angle_order="yzx", degrees=True,
           axes="FRU", length=0.01, angle_names=("pitch", "yaw", "roll"), angle_signs="+--", names_columns=True,
           sources=(
        ("quaternion", "FQuat X, Y, Z, W (dev.epicgames.com TQuat constructor)"),
        ("euler", "FRotator(Pitch, Yaw, Roll) as FRotator::Quaternion computes it (UnrealMath.cpp: X = CR·SP·SY − "
                  "SR·CP·CY, Y = −CR·SP·CY − SR·CP·SY, Z = CR·CP·SY − SR·SP·CY, W = CR·CP·CY + SR·SP·SY): yaw "
                  "about Z, then pitch about Y, then roll about X (ZYX intrinsic), pitch and roll negated; "
                  "written pitch, yaw, roll, as FRotator::ToString prints P= Y= R="),
        ("unit", "degrees (FRotator)"),
        ("length", "centimetres: Unreal units are cm (Epic's GLTFConversions multiplies glTF's metres by 100)"),
        ("axes", "left-handed, x forward, y right, z up (MathWorks: coordinate systems for Unreal Engine "
                 "simulation); to ROS y ↦ −y (carla ros-bridge transforms.py)"),)),
    Preset("blender", "Blender (Python API)", scalar_last=False, euler="xyz", degrees=False, axes="LBU", sources=(
        ("quaternion", "rotation_mode QUATERNION is W, X, Y, Z (docs.blender.org object_rotation_mode_items)"),
        ("euler", "Euler mode 'XYZ' is extrinsic: x, then y, then z about the fixed axes "
                  "(pytransform3d transformation_ambiguities; pytorch3d PR 1364)"),
        ("unit", "radians in the Python API and files (the UI shows degrees: --degrees beside the preset)"),
        ("axes", "right-handed, z up, front view looks along +Y so an object's front faces −Y: x left of the "
                 "object, y back (LBU); the glTF exporter's matrix [[1,0,0],[0,0,1],[0,−1,0]] takes it to "
                 "glTF's LUF (derived from atteneder's gist of the exporter)"),)),
    Preset("threejs", "three.js", scalar_last=True, euler="XYZ", degrees=False, axes="LUF", matrix_order="column",
           sources=(
        ("quaternion", "Quaternion(x, y, z, w) (three.js Quaternion constructor, via the three_dart port)"),
        ("euler", "Euler default order 'XYZ', intrinsic Tait-Bryan (threejs-math Euler.d.ts)"),
        ("unit", "radians"),
        ("axes", "right-handed, +Y up: glTF's axes (LUF), since GLTFLoader applies a node's rotation unchanged "
                 "(examples/jsm/loaders/GLTFLoader.js: node.quaternion.fromArray( nodeDef.rotation ))"),
        ("matrix", "Matrix4.elements and Matrix3.elements are column-major (threejs.org docs, Matrix4)"),)),
    Preset("gltf", "glTF 2.0", scalar_last=True, axes="LUF", matrix_order="column", sources=(
        ("quaternion", "node.rotation is (x, y, z, w), w the scalar (glTF node.schema.json)"),
        ("axes", "right-handed, +Y up, +Z forward, −X right: x left (LUF) "
                 "(registry.khronos.org glTF 2.0 spec, coordinate system and units)"),
        ("matrix", "node.matrix: 'A floating-point 4x4 transformation matrix stored in column-major order' "
                   "(glTF node.schema.json)"),)),
    Preset("ardupilot", "ArduPilot logs (ATT, XKQ)", scalar_last=False, euler="ZYX", angle_order="xyz", degrees=True,
           axes="FRD", wrap="z", angle_names=("roll", "pitch", "yaw"), sources=(
               ("quaternion", "XKQ's Q1..Q4 are w, x, y, z (AP_Math/quaternion.h: q1 is the scalar)"),
               ("euler", "3-2-1 Tait-Bryan (yaw, pitch, roll), as AP_Math Quaternion::to_euler; the ATT "
                         "message writes Roll, Pitch, Yaw in that order"),
               ("unit", "degrees (ATT Roll, Pitch, Yaw)"),
               ("wrap", "ATT's Yaw (and DesYaw) in [0, 360): --wrap 360 for the yaw alone"),
               ("axes", "FRD body, NED world (ArduPilot's EKF frames), as px4"),)),
    Preset("coremotion", "iOS Core Motion (CMAttitude)", scalar_last=True, euler="ZXY", angle_order="yxz",
           degrees=False, angle_names=("roll", "pitch", "yaw"), sources=(
               ("quaternion", "CMQuaternion x, y, z, w (developer.apple.com/documentation/coremotion/cmquaternion)"),
               ("euler", "CMAttitude's roll is about y, pitch about x, yaw about z; the order is not documented: "
                         "yaw, then pitch, then roll about the turned axes (Z-X-Y intrinsic) is derived from the "
                         "formulas developers quote; written roll, pitch, yaw"),
               ("unit", "radians (CMAttitude roll, pitch, yaw)"),
               ("axes", "the reference frame is chosen per app (CMAttitudeReferenceFrame: Z vertical, X arbitrary, "
                        "magnetic or true north): none fixed; --in-axes FLU for xMagneticNorthZVertical"),)),
    Preset("android", "Android rotation-vector sensor", scalar_last=True, degrees=False, axes="RFU", sources=(
        ("quaternion", "TYPE_ROTATION_VECTOR values x·sin(θ/2), y·sin(θ/2), z·sin(θ/2)[, cos(θ/2)] "
                       "(SensorEvent.java); SensorManager.getQuaternionFromVector returns w, x, y, z instead"),
        ("euler", "getOrientation's azimuth, pitch, roll turn about −z, −x and y: none fixed here"),
        ("unit", "radians"),
        ("axes", "world x east, y north, z up (ENU = RFU, SensorManager.getRotationMatrix); the device's x right, "
                 "y to the top, z out of the screen, which is RFU lying flat"),)),
    Preset("jpl", "JPL quaternions (Trawny & Roumeliotis; MSCKF, Kalibr)", scalar_last=True, passive=True, sources=(
        ("quaternion", "q̄ = [q1 q2 q3 q4], q4 the scalar, with ij = −k (Trawny & Roumeliotis 2005, "
                       "'Indirect Kalman Filter for 3D Attitude Estimation', eq. 1-2)"),
        ("matrix", "C(q̄) transforms coordinates (passive): the same numbers read as a Hamilton x, y, z, w "
                   "quaternion rotate by C(q̄)ᵀ, so --scalar-last --passive is exactly this convention"),)),
    Preset("maya", "Autodesk Maya", euler="xyz", degrees=True, sources=(
        ("euler", "rotateOrder xyz (the default, 0): X first, then Y, then Z about the parent's axes "
                  "(Maya rotateOrder enum; 'Z parent > Y > X')"),
        ("unit", "degrees (Maya preferences, the default angular unit)"),
        ("axes", "up axis Y or Z by preference, and the docs disagree on the default: none fixed"),)),
    Preset("usd", "OpenUSD (GfQuat, xformOp:rotateXYZ)", scalar_last=False, euler="xyz", degrees=True, sources=(
        ("quaternion", "GfQuatf(real, i, j, k): w, x, y, z (openusd.org GfQuatf)"),
        ("euler", "xformOp:rotateXYZ: 'the first axis named is the most local', X applied first "
                  "(usd xformOp.h)"),
        ("unit", "degrees (xformOp rotations)"),
        ("axes", "the stage's upAxis, Y or Z (fallback Y): none fixed"),)),
    Preset("opencv", "OpenCV (cv::Rodrigues, cv::Quat, cameras)", scalar_last=False, degrees=False, axes="RDF",
           rotvec=True, camera=True, sources=(
               ("quaternion", "cv::Quat stores w, x, y, z"),
               ("rotvec", "solvePnP's rvec is a rotation vector in radians, cv::Rodrigues (docs.opencv.org calib3d)"),
               ("unit", "radians"),
               ("axes", "camera x right, y down, z forward (RDF) (colmap.github.io/format.html; OpenCV calib3d); "
                        "a camera's axes only: the world is the other side's"),)),
    Preset("opengl-camera", "OpenGL camera (eye space)", camera=True, axes="RUB", sources=(
        ("axes", "eye space: the camera looks down −z, x right, y up (RUB) (OpenGL Programming Guide, "
                 "'Viewing': gluLookAt); a camera's axes only: the world is the other side's"),)),
    Preset("nerf", "NeRF / instant-ngp / nerfstudio transforms.json cameras", camera=True, axes="RUB", sources=(
        ("axes", "transform_matrix is camera-to-world with OpenGL camera axes, x right, y up, z back (RUB): "
                 "nerfstudio's colmap_utils flips the y and z columns of COLMAP's (c2w[0:3, 1:3] *= -1), as "
                 "instant-ngp's colmap2nerf.py does; a camera's axes only: the world is the other side's"),)),
    Preset("blender-camera", "Blender camera object", scalar_last=False, euler="xyz", degrees=False, camera=True,
           axes="RUB", sources=(
               ("quaternion", "rotation_mode QUATERNION is W, X, Y, Z, as blender"),
               ("euler", "Euler mode 'XYZ' is extrinsic, as blender"),
               ("unit", "radians in the Python API, as blender"),
               ("axes", "a camera object looks down its local −Z with +Y up (RUB), as OpenGL's eye space "
                        "(docs.blender.org, Camera objects); a camera's axes only: the world is the other side's"),)),
    Preset("pytorch3d", "PyTorch3D cameras", scalar_last=False, degrees=False, camera=True, axes="LUF", sources=(
        ("quaternion", "pytorch3d.transforms quaternion_to_matrix: 'real part first', w, x, y, z"),
        ("unit", "radians (euler_angles_to_matrix)"),
        ("axes", "camera +X left, +Y up, +Z into the scene (LUF) (pytorch3d docs/notes/cameras.md); its R is "
                 "applied to row vectors (X_cam = X_world·R + T); a camera's axes only: the world is the other "
                 "side's"),)),
    Preset("openxr", "OpenXR (XrPosef, XrTime)", scalar_last=True, axes="RUB", time_unit="ns", sources=(
        ("quaternion", "XrQuaternionf {x, y, z, w} (OpenXR 1.0 spec, XrQuaternionf)"),
        ("axes", "right-handed, +X right, +Y up, −Z forward (RUB), metres (OpenXR 1.0 spec, 'Coordinate "
                 "System': reference spaces and view space)"),
        ("time", "XrTime: a signed 64-bit count of nanoseconds, its epoch the runtime's (not Unix time): "
                 "a time column that names no unit is ns"),)),
    Preset("webxr", "WebXR (XRRigidTransform, XRFrame.predictedDisplayTime)", scalar_last=True, axes="RUB",
           time_unit="ms", matrix_order="column", sources=(
               ("quaternion", "XRRigidTransform.orientation is a DOMPointReadOnly x, y, z, w (WebXR Device API)"),
               ("axes", "+X right, +Y up, −Z forward (RUB), metres, as OpenXR (WebXR Device API, 'Spaces')"),
               ("time", "DOMHighResTimeStamp: milliseconds (XRFrame.predictedDisplayTime, "
                        "requestAnimationFrame's time)"),
               ("matrix", "XRRigidTransform.matrix: a Float32Array of 16, column-major (WebXR Device API)"),)),
)

PRESET_NAMES = tuple(p.name for p in PRESETS)


def preset(name: str) -> Preset:
    """The preset called ``name`` (case-insensitive), or ValueError naming them all."""
    for p in PRESETS:
        if p.name == name.lower():
            return p
    raise ValueError(f"Expected a convention, one of {', '.join(PRESET_NAMES)}; got {name!r}")

