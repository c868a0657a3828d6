#!/usr/bin/env bash
# kane's tree forms against Pinocchio on robots kane has never seen: example-robot-data's URDF
# files. Writes a Pinocchio fixture per robot (robots_pinocchio.py --urdf) and the manifest into
# $OUT, then runs tests/robots.rs's ignored `unseen_robots_match_pinocchio` on them. Nothing it
# writes is committed.
#
#   python3 -m venv /tmp/erd && /tmp/erd/bin/pip install example-robot-data
#   python3 -m venv /tmp/pin && /tmp/pin/bin/pip install pin==4.1.0
#   tests/reference/unseen_robots.sh            # from the workspace root
#   tests/reference/unseen_robots.sh --derivatives
#
# With --derivatives the fixtures are Pinocchio's analytic derivatives (derivatives_pinocchio.py,
# into /tmp/kane-unseen-derivatives) and the test is tests/derivatives.rs's ignored
# `unseen_robots_derivatives_match_pinocchio`.
#
# Environment: PYTHON (with Pinocchio 4.1.0; bench/peers/.venv's if there, else /tmp/pin's),
# ROBOTS (example-robot-data's robots directory), OUT (/tmp/kane-unseen), STATES (20).
set -euo pipefail
cd "$(dirname "$0")/../.."
if [[ -z "${PYTHON:-}" ]]; then
    PYTHON=/tmp/pin/bin/python
    [[ -x bench/peers/.venv/bin/python ]] && PYTHON=bench/peers/.venv/bin/python
fi
ROBOTS=${ROBOTS:-/tmp/erd/lib/python3.11/site-packages/cmeel.prefix/share/example-robot-data/robots}
SCRIPT=robots_pinocchio.py TEST=(robots unseen_robots_match_pinocchio) FIXTURES=KANE_PINOCCHIO_FIXTURES
if [[ "${1:-}" == --derivatives ]]; then
    SCRIPT=derivatives_pinocchio.py TEST=(derivatives unseen_robots_derivatives_match_pinocchio)
    FIXTURES=KANE_DERIVATIVE_FIXTURES OUT=${OUT:-/tmp/kane-unseen-derivatives}
elif [[ -n "${1:-}" ]]; then
    echo "usage: $0 [--derivatives]" >&2
    exit 2
fi
OUT=${OUT:-/tmp/kane-unseen}
STATES=${STATES:-20}

# name, URDF under $ROBOTS, base. Kane refuses the three romeo files by name (an inertia that
# breaks the triangle inequality; joints that move nothing massive): listed by the test.
ROBOT_LIST="
g1 g1_description/urdf/g1_29dof_rev_1_0.urdf fixed
g1_floating g1_description/urdf/g1_29dof_rev_1_0.urdf floating
g1_with_hand_floating g1_description/urdf/g1_29dof_with_hand_rev_1_0.urdf floating
talos_reduced talos_data/robots/talos_reduced.urdf fixed
talos_reduced_floating talos_data/robots/talos_reduced.urdf floating
talos_reduced_box_floating talos_data/robots/talos_reduced_box.urdf floating
talos_reduced_corrected_floating talos_data/robots/talos_reduced_corrected.urdf floating
talos_full_v2_floating talos_data/robots/talos_full_v2.urdf floating
talos_full_v2_box_floating talos_data/robots/talos_full_v2_box.urdf floating
talos_left_arm talos_data/robots/talos_left_arm.urdf fixed
go2 go2_description/urdf/go2.urdf fixed
go2_floating go2_description/urdf/go2.urdf floating
go1_floating go1_description/urdf/go1.urdf floating
a1_floating a1_description/urdf/a1.urdf floating
b1_floating b1_description/urdf/b1.urdf floating
b1_z1_floating b1_description/urdf/b1-z1.urdf floating
laikago_floating laikago_description/urdf/laikago.urdf floating
anymal_b_floating anymal_b_simple_description/robots/anymal.urdf floating
anymal_c_floating anymal_c_simple_description/urdf/anymal.urdf floating
anymal_kinova_floating anymal_b_simple_description/robots/anymal-kinova.urdf floating
hyq_floating hyq_description/robots/hyq_no_sensors.urdf floating
solo_floating solo_description/robots/solo.urdf floating
erd_solo12_floating solo_description/robots/solo12.urdf floating
quadruped_floating quadruped_description/urdf/quadruped.urdf floating
bolt_floating bolt_description/robots/bolt.urdf floating
centauro centauro_description/urdf/centauro.urdf fixed
centauro_floating centauro_description/urdf/centauro.urdf floating
human_floating human_description/robots/human.urdf floating
icub_floating icub_description/robots/icub.urdf floating
icub_reduced_floating icub_description/robots/icub_reduced.urdf floating
romeo_floating romeo_description/urdf/romeo.urdf floating
romeo_small_floating romeo_description/urdf/romeo_small.urdf floating
romeo_laas_small_floating romeo_description/urdf/romeo_laas_small.urdf floating
simple_humanoid_floating simple_humanoid_description/urdf/simple_humanoid.urdf floating
simple_humanoid_classical_floating simple_humanoid_description/urdf/simple_humanoid_classical.urdf floating
alexander_floating alexander_description/urdf/alexander_v1.lowerBodyOnly.urdf floating
alex_nub alex_description/urdf/alex_nub_hands.urdf fixed
alex_sake alex_description/urdf/alex_sake_hands.urdf fixed
alex_psyonic alex_description/urdf/alex_psyonic_hands.urdf fixed
kinova kinova_description/robots/kinova.urdf fixed
xarm7 xarm_description/urdf/xarm7.urdf fixed
z1 z1_description/urdf/z1.urdf fixed
so100 so_arm_description/urdf/so100.urdf fixed
so101 so_arm_description/urdf/so101.urdf fixed
erd_panda panda_description/urdf/panda.urdf fixed
erd_panda_collision panda_description/urdf/panda_collision.urdf fixed
baxter baxter_description/urdf/baxter.urdf fixed
pr2 pr2_description/urdf/pr2.urdf fixed
tiago tiago_description/robots/tiago.urdf fixed
tiago_no_hand tiago_description/robots/tiago_no_hand.urdf fixed
tiago_dual tiago_description/robots/tiago_dual.urdf fixed
tiago_pro tiago_pro_description/robots/tiago_pro.urdf fixed
ur3_robot ur_description/urdf/ur3_robot.urdf fixed
ur3_gripper ur_description/urdf/ur3_gripper.urdf fixed
ur5_robot ur_description/urdf/ur5_robot.urdf fixed
ur5_gripper ur_description/urdf/ur5_gripper.urdf fixed
ur10 ur_description/urdf/ur10_robot.urdf fixed
ur10_limited ur_description/urdf/ur10_joint_limited_robot.urdf fixed
allegro_left allegro_hand_description/urdf/allegro_left_hand.urdf fixed
allegro_right allegro_hand_description/urdf/allegro_right_hand.urdf fixed
finger_edu finger_edu_description/robots/finger_edu.urdf fixed
twodofs asr_twodof_description/urdf/TwoDofs.urdf fixed
double_pendulum double_pendulum_description/urdf/double_pendulum.urdf fixed
double_pendulum_continuous double_pendulum_description/urdf/double_pendulum_continuous.urdf fixed
double_pendulum_simple double_pendulum_description/urdf/double_pendulum_simple.urdf fixed
quadrotor_floating hector_description/robots/quadrotor_base.urdf floating
iris_floating iris_description/robots/iris.urdf floating
iris_simple_floating iris_description/robots/iris_simple.urdf floating
hextilt_floating hextilt_description/urdf/hextilt_flying_arm_5.urdf floating
borinot_floating borinot_description/urdf/borinot_flying_arm_2.urdf floating
"

rm -f "$OUT/manifest.tsv"
while read -r name urdf base; do
    [[ -n "$name" ]] || continue
    floating=()
    [[ "$base" == floating ]] && floating=(--floating)
    "$PYTHON" "tests/reference/$SCRIPT" --urdf "$ROBOTS/$urdf" --name "$name" "${floating[@]}" \
        --out "$OUT" --states "$STATES"
done <<< "$ROBOT_LIST"
env "$FIXTURES=$OUT" cargo test -p kane-tests --test "${TEST[0]}" "${TEST[1]}" -- --ignored --nocapture
