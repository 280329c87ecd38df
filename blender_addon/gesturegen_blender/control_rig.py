"""Control rigs: armatures a user animates through controls, whose deform bones follow by
constraints (so keys on the deform bones would be overridden). Recognised by the rig's own data:
a generated Rigify rig carries the custom property "rig_id" on its armature data (Rigify writes it
on generation; its UI script looks for it) and its DEF- deform bones — the built-in "rigify" bone
map then names the FK controls. Any other control rig is used through a bone-map file that names
its controls ("controls", "fk_switches": docs/blender_addon.md).

How the keys are found, per scene frame (frames and fps as op_generate describes):
1. the DEFORM skeleton (rig_description.describe(..., deform_only=True)) is retargeted like any
   rig, giving each deform bone's target pose matrix in ARMATURE space
   (gesturegen.retarget_armature_space);
2. the FK switches are set (Rigify: IK_FK = 1 on each arm, so the arms follow their FK chains);
3. the controls' rotations (pose-bone basis quaternions, w first) are solved through Blender's own
   evaluation of the rig — constraints, drivers, B-bones and all — until the evaluated deform bones
   match the targets. Each control moves one measured thing:
     spine       (chest)     the body frame of the deform joints: up = spine→neck, left = from the
                             right clavicle's head to the left's (joints the clavicles do not move);
     neck, head              the rotation of the mapped neck / head deform bone;
     l_clavicle  (shoulder)  the rotation of the deform bone the upper arm hangs from;
     l_shoulder, l_elbow, l_wrist  (the FK chain)  the rotation of the upper arm, forearm and hand.
   A part is measured on the ORG bone a deform bone was made from when the rig has one (Rigify:
   its deform segments share out the limb's twist, DEF-upper_arm.L keeping the shoulder's and its
   .001 segment taking half the forearm's, while ORG-upper_arm.L follows the FK control whole and
   has the deform bone's rest), with the deform bone's target carried over by their rest offset.
   With C a control's evaluated armature-space rotation, b its basis, M its measure and T its
   target: X = C·b⁻¹ is the frame the basis is applied in and K = C⁻¹·M ties the measure to the
   control, so b ← X'⁻¹·T·K⁻¹ is exact in one step wherever a control moves its measure rigidly
   (Rigify's FK arms), X' being where that frame will be once the parent part has moved this step:
   carried by the parent's control when that control is an ancestor of the part's bone (Rigify's
   head hangs from the neck control), else by the parent's measure, taken to reach its target
   (Rigify's arm hangs from ORG-shoulder, the clavicle's measure). The chest bends the spine only partly and not quite about
   the axis it turns by, so a part that hangs from no other takes Newton steps with a Jacobian
   (world turn of its measure per turn of its basis) started rigid and corrected by Broyden's rule
   after each step, kept from frame to frame. Every part is updated from one evaluation of the rig;
   this is repeated until every measure is within 0.05° of its target (0.3° for the neck and head)
   or stops improving (8
   evaluations at most; each frame starts from the last two frames' answers carried on at their
   rate).
The meshes the armature deforms are switched off in the viewport during the solve (they do not
change the bones) and switched back after."""
import math

import numpy as np

# Parts in solving order, each with the part it hangs from.
_PARTS = (("spine", None), ("neck", "spine"), ("head", "neck"),
          ("l_clavicle", "spine"), ("l_shoulder", "l_clavicle"), ("l_elbow", "l_shoulder"), ("l_wrist", "l_elbow"),
          ("r_clavicle", "spine"), ("r_shoulder", "r_clavicle"), ("r_elbow", "r_shoulder"), ("r_wrist", "r_elbow"))
_TOLERANCE_DEG = 0.05
# The neck and head follow the chest through Rigify's neck-follow blend, not rigidly, so they
# settle a step or two later; a tenth of a degree less there saves those evaluations.
_HEAD_TOLERANCE_DEG = 0.3
_FIRST_FRAME_ITERATIONS = 8
_ITERATIONS = 8


def find_controls(armature, bonemap_document):
    """The control-rig part of a bone-map document ({"controls", "fk_switches"}) when the
    armature has every control it names, else None (key the deform bones directly)."""
    controls = bonemap_document.get("controls") or {}
    if not controls:
        return None
    bones = armature.pose.bones
    if any(name not in bones for name in controls.values()):
        return None
    switches = [s for s in bonemap_document.get("fk_switches") or [] if s["bone"] in bones]
    return {"controls": dict(controls), "fk_switches": switches}


def is_generated_rigify(armature):
    """A rig Rigify generated: its armature data carries "rig_id" and it has DEF- bones."""
    return armature.data.get("rig_id") is not None and any(b.name.startswith("DEF-") for b in armature.data.bones)


def _rotation(matrix):
    """The rotation of a 4×4 or 3×3 (possibly scaled) matrix, orthonormalised (polar part)."""
    m = np.asarray(matrix, dtype=np.float64)[:3, :3]
    u, _s, vt = np.linalg.svd(m)
    r = u @ vt
    if np.linalg.det(r) < 0:
        u[:, -1] *= -1
        r = u @ vt
    return r


def _body_frame(spine, neck, l_shoulder, r_shoulder):
    """Columns left, up, forward (= left × up) from joint positions (armature space)."""
    up = neck - spine
    up = up / np.linalg.norm(up)
    left = l_shoulder - r_shoulder
    left = left - up * left.dot(up)
    left = left / np.linalg.norm(left)
    return np.column_stack([left, up, np.cross(left, up)])


def _angle_deg(a, b):
    c = (np.trace(a.T @ b) - 1) / 2
    return math.degrees(math.acos(max(-1.0, min(1.0, c))))


def _angle_axis(r):
    """(angle in radians, unit axis) of a rotation matrix."""
    angle = math.acos(max(-1.0, min(1.0, (np.trace(r) - 1) / 2)))
    axis = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    norm = np.linalg.norm(axis)
    if norm < 1e-9:
        if angle < 1e-6:
            return 0.0, np.array([1.0, 0.0, 0.0])
        w, v = np.linalg.eigh((r + r.T) / 2)  # a half turn: the axis is the eigenvector of +1
        return angle, v[:, np.argmax(w)]
    return angle, axis / norm


def _rotation_vector(r):
    """The rotation vector (axis × angle, radians) of a rotation matrix."""
    angle, axis = _angle_axis(r)
    return axis * angle


def _rotation_of_vector(v):
    angle = np.linalg.norm(v)
    return np.eye(3) if angle < 1e-12 else _rotation_about(v / angle, angle)


def _rotation_about(axis, angle):
    """Rodrigues: the rotation by `angle` radians about unit `axis`."""
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * (k @ k)


def _quaternion_wxyz(r):
    """Unit quaternion (w, x, y, z) of a rotation matrix."""
    from mathutils import Matrix

    q = Matrix(r.tolist()).to_quaternion()
    return np.array([q.w, q.x, q.y, q.z])


def _extrapolate(q0, q1):
    """q1 · (q0⁻¹ · q1): the rotation one more step on at the same rate (w-first quaternions)."""
    from mathutils import Quaternion

    a, b = Quaternion(q0.tolist()), Quaternion(q1.tolist())
    step = a.rotation_difference(b)  # a @ step == b
    return np.array(b @ step, dtype=np.float64)


def _matrix_of(q):
    from mathutils import Quaternion

    return np.array(Quaternion(q).to_matrix(), dtype=np.float64)


class ControlSolve:
    """Solves the controls of `armature` for the deform targets of one retargeting."""

    def __init__(self, armature, view_layer, controls, deform_map, deform_parents, targets):
        """controls: {part: control bone}; deform_map: {ted10 joint: deform bone}; deform_parents:
        {deform bone: its deform parent}; targets: gesturegen.retarget_armature_space's result."""
        self.armature = armature
        self.view_layer = view_layer
        self.index = {name: i for i, name in enumerate(targets["names"])}
        self.targets = targets["matrices"]
        self.parts = []  # (part, control, measured bone or None for the body frame, parent part)
        self.offsets = {}  # measured bone → rest(deform bone)⁻¹ · rest(measured bone), armature space
        self.deform_of = {}  # measured bone → the deform bone whose target it follows
        bones = armature.data.bones
        present = set()
        for part, parent in _PARTS:
            if part not in controls:
                continue
            if part == "spine":
                deform = None
            elif part.endswith("_clavicle"):
                deform = deform_parents.get(deform_map.get(part[0] + "_shoulder"))
            else:
                deform = deform_map.get(part)
            if part != "spine" and deform not in self.index:
                continue
            measured = deform
            if deform is not None:
                # A Rigify deform bone splits its limb's twist with its neighbours (DEF-upper_arm.L
                # keeps the shoulder's, its .001 segment takes half the forearm's); the ORG bone it
                # was made from follows the FK control whole, and has the same rest.
                twin = "ORG-" + deform[len("DEF-"):] if deform.startswith("DEF-") else None
                if twin in bones:
                    measured = twin
                rest = lambda name: np.array(bones[name].matrix_local, dtype=np.float64)[:3, :3]
                self.offsets[measured] = rest(deform).T @ rest(measured)
                self.deform_of[measured] = deform
            while parent is not None and parent not in present:
                parent = dict(_PARTS)[parent]
            self.parts.append((part, controls[part], measured, parent))
            present.add(part)
        # How a part's frame moves when its parent part moves: with the parent's CONTROL when that
        # control is one of its bone's ancestors (Rigify's head hangs from the neck control, whose
        # measure, the first neck bone, turns only partly), else with the parent's measure (the
        # arm hangs from ORG-shoulder, the clavicle's measure).
        self.follows_control = {}
        control_of = {part: control for part, control, _m, _p in self.parts}
        measure_of = {part: measured for part, _c, measured, _p in self.parts}
        for part, control, _m, parent in self.parts:
            if parent is None:
                continue
            ancestors = {bone.name for bone in bones[control].parent_recursive}
            self.follows_control[part] = (measure_of[parent] not in ancestors and control_of[parent] in ancestors)
        # The body frame from joints the clavicles do not move: the spine and neck joints and the
        # clavicles' own heads (the shoulder joints where the rig has no clavicle bones).
        sides = [deform_parents.get(deform_map[j]) or deform_map[j] for j in ("l_shoulder", "r_shoulder")]
        sides = [c if c in self.index and c not in (deform_map["spine"], deform_map["neck"]) else deform_map[j]
                 for c, j in zip(sides, ("l_shoulder", "r_shoulder"))]
        self.frame_joints = [deform_map["spine"], deform_map["neck"], *sides]
        self.iterations = []    # evaluations of the rig per frame, for the report
        # Per frame, degrees: how far the evaluated body frame (spine→neck up, the shoulders' line)
        # is from the retargeting's — the chest turns the spine above its pivot only.
        self.body_frame_errors = []

    def _measure(self, part_measured, matrix_of_bone):
        if part_measured is None:
            spine, neck, left, right = (np.asarray(matrix_of_bone(name))[:3, 3] for name in self.frame_joints)
            return _body_frame(spine, neck, left, right)
        return _rotation(matrix_of_bone(part_measured))

    def _targets(self, frame):
        m = self.targets[frame]
        out = {}
        for part, _control, measured, _parent in self.parts:
            if measured is None:
                out[part] = self._measure(None, lambda name: m[self.index[name]])
            else:
                out[part] = _rotation(m[self.index[self.deform_of[measured]]]) @ self.offsets[measured]
        return out

    def _evaluated(self, bases):
        pose = self.armature.pose.bones
        for (_part, control, _measured, _parent), q in zip(self.parts, bases):
            pose[control].rotation_quaternion = q.tolist()
        self.view_layer.update()
        measures = {part: self._measure(measured, lambda name: pose[name].matrix)
                    for part, _control, measured, _parent in self.parts}
        controls = [_rotation(pose[control].matrix) for _part, control, _m, _p in self.parts]
        return measures, controls

    def solve(self, progress=None):
        """Basis quaternions (frames, 4) per control bone, w first, hemisphere-continuous, and
        the largest remaining measure error in degrees."""
        pose = self.armature.pose.bones
        for _part, control, _m, _p in self.parts:
            pose[control].rotation_mode = "QUATERNION"
        bases = [np.array(pose[control].rotation_quaternion, dtype=np.float64) for _p, control, _m, _pp in self.parts]
        frames = self.targets.shape[0]
        out = np.zeros((len(self.parts), frames, 4), dtype=np.float32)
        # Parts that hang from no other (the chest) move their measure only partly and not quite
        # about the axis they turn by: each keeps a Jacobian (world turn of the measure per turn of
        # its basis), started rigid (the frame the basis is applied in) and corrected by Broyden's
        # rule after every step, carried from frame to frame.
        index = {part: i for i, (part, _c, _m, _p) in enumerate(self.parts)}
        jacobians = {}
        worst = 0.0
        for frame in range(frames):
            target = self._targets(frame)
            if frame >= 2:  # start from where the last two frames were heading
                bases = [_extrapolate(out[i, frame - 2], out[i, frame - 1]) for i in range(len(self.parts))]
            measured, controls = self._evaluated(bases)
            evaluations = 1
            limit = _FIRST_FRAME_ITERATIONS if frame == 0 else _ITERATIONS
            stalls = [0] * len(self.parts)
            while True:
                errors = [_angle_deg(measured[p], target[p]) for p, _c, _m, _pp in self.parts]
                settled = [e < (_HEAD_TOLERANCE_DEG if self.parts[i][0] in ("neck", "head") else _TOLERANCE_DEG)
                           or stalls[i] >= 2 for i, e in enumerate(errors)]
                if all(settled) or evaluations >= limit:
                    break
                new_bases, steps = [], []
                turned = {}  # part → world rotation its control makes this step (control-carried children)
                for i, ((part, _control, _m, parent), b, c) in enumerate(zip(self.parts, bases, controls)):
                    basis = _matrix_of(b)
                    x = c @ basis.T                      # the frame the basis is applied in, as it is now
                    if parent is not None:
                        # Where that frame will be once the parent part has moved this step.
                        if self.follows_control[part]:
                            x = turned[parent] @ x
                        else:
                            m_parent = measured[parent]
                            after = m_parent if settled[index[parent]] else target[parent]
                            x = after @ m_parent.T @ x
                    if settled[i] and (parent is None or settled[index[parent]]):
                        new = basis
                        steps.append(None)
                    elif parent is None:
                        jacobian = jacobians.setdefault(i, x.copy())
                        step = np.linalg.solve(jacobian, _rotation_vector(target[part] @ measured[part].T))
                        if np.linalg.norm(step) > 0.5:
                            step *= 0.5 / np.linalg.norm(step)
                        steps.append(step)
                        new = _rotation(_rotation_of_vector(step) @ basis)
                    else:
                        k = c.T @ measured[part]         # control → its measure
                        new = _rotation(x.T @ target[part] @ k.T)  # exact for a control that moves it rigidly
                        steps.append(None)
                    turned[part] = (x @ new) @ c.T
                    new_bases.append(_quaternion_wxyz(new))
                before = [_rotation_vector(target[p] @ measured[p].T) for p, _c, _m, _pp in self.parts]
                bases = new_bases
                measured, controls = self._evaluated(bases)
                evaluations += 1
                for i, (part, _c, _m, parent) in enumerate(self.parts):
                    if steps[i] is None:
                        continue
                    after_error = _rotation_vector(target[part] @ measured[part].T)
                    change = before[i] - after_error
                    jacobian = jacobians[i]
                    jacobian += np.outer(change - jacobian @ steps[i], steps[i]) / steps[i].dot(steps[i])
                    stalls[i] = stalls[i] + 1 if np.linalg.norm(after_error) > 0.9 * np.linalg.norm(before[i]) else 0
            self.iterations.append(evaluations)
            worst = max(worst, max(errors))
            pose_now = self.armature.pose.bones
            frame_target = self.targets[frame]
            self.body_frame_errors.append(_angle_deg(
                self._measure(None, lambda name: pose_now[name].matrix),
                self._measure(None, lambda name: frame_target[self.index[name]])))
            for i, b in enumerate(bases):
                q = np.asarray(b, dtype=np.float64)
                if frame and q.dot(out[i, frame - 1]) < 0:
                    q = -q
                out[i, frame] = q
                bases[i] = q
            if progress:
                progress(frame + 1, frames)
        return {control: out[i] for i, (_part, control, _m, _p) in enumerate(self.parts)}, worst


def set_fk_switches(armature, switches):
    """Sets each switch's custom property; returns [(data path, value)] for keying."""
    paths = []
    for switch in switches:
        bone = armature.pose.bones[switch["bone"]]
        bone[switch["property"]] = float(switch["value"])
        paths.append((bone.path_from_id() + f'["{switch["property"]}"]', float(switch["value"]), switch["bone"]))
    return paths


def key_fk_switches(keys, paths, frame):
    """One CONSTANT key per switch at `frame` (keys: action_writer.replace_action's), so the
    animation holds the limbs in FK."""
    for data_path, value, bone_name in paths:
        curve = keys.new_fcurve(data_path, 0, bone_name)
        key = curve.keyframe_points.insert(frame, value)
        key.interpolation = "CONSTANT"


class MeshesHidden:
    """Context manager: the armature's deformed meshes off in the viewport while solving."""

    def __init__(self, meshes):
        self.modifiers = [m for obj in meshes for m in obj.modifiers if m.type == "ARMATURE" and m.show_viewport]

    def __enter__(self):
        for modifier in self.modifiers:
            modifier.show_viewport = False
        return self

    def __exit__(self, *_exc):
        for modifier in self.modifiers:
            modifier.show_viewport = True
        return False
