"""Optional cross-check of the plastic impact kane_runtime::hybrid applies when solo12 lands
on its four feet (tests/hybrid.rs, solo12_dropped_onto_its_feet_...): Pinocchio's
impulseDynamics with restitution 0 at the same state, against the runtime's speeds after.

    KANE_HYBRID_IMPACT_JSON=/tmp/impact.json cargo test -p kane-tests --test hybrid solo12_dropped
    python3 tests/reference/hybrid_impact_pinocchio.py /tmp/impact.json

Needs numpy and Pinocchio (4.1: bench/peers/run.sh installs one); not part of cargo test.
Prints the relative difference (2-norm); 2026-12-21: 3.1e-16.
"""
import json
import sys

import numpy as np
import pinocchio as pin

ROOT = __file__.rsplit("/tests/", 1)[0]


def main(path):
    d = json.load(open(path))
    q, u_minus, u_plus = (np.array(d[k]) for k in ("q", "u_minus", "u_plus"))
    # Pinocchio's free-flyer: q = [x y z, qx qy qz qw, joints], v = [v; w] in the base's axes,
    # then the joints, in the file's depth-first order: kane's free module's order.
    model = pin.buildModelFromUrdf(f"{ROOT}/robots/urdf/solo12.urdf", pin.JointModelFreeFlyer())
    data = model.createData()
    cmodels = []
    for name in ("FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"):
        frame = model.frames[model.getFrameId(name)]
        cmodels.append(pin.RigidConstraintModel(pin.ContactType.CONTACT_3D, model, frame.parentJoint,
                                                frame.placement, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED))
    cmodels = pin.StdVec_RigidConstraintModel(cmodels)
    cdatas = pin.StdVec_RigidConstraintData([c.createData() for c in cmodels])
    pin.initConstraintDynamics(model, data, cmodels, cdatas)
    v_plus = pin.impulseDynamics(model, data, q, u_minus, cmodels, cdatas, 0.0,
                                 pin.ProximalSettings(1e-15, 1e-15, 200)).copy()
    err = np.linalg.norm(v_plus - u_plus) / np.linalg.norm(v_plus)
    print(f"Pinocchio {pin.__version__} impulseDynamics (r_coeff 0) against kane's hybrid impact: "
          f"{err:.1e} relative")
    return 0 if err <= 1e-10 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
