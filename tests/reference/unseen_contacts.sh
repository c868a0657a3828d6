#!/usr/bin/env bash
# kane's contact sets against Pinocchio on robots kane has never seen (example-robot-data's
# quadrupeds, bipeds and humanoids, floating, on point feet and 6-D soles): a fixture per set
# (contacts_pinocchio.py --urdf) and the manifest into $OUT, then tests/contacts.rs's ignored
# `unseen_contact_sets_match_pinocchio` on them. Nothing it writes is committed.
#
#   python3 -m venv /tmp/erd && /tmp/erd/bin/pip install example-robot-data
#   python3 -m venv /tmp/pin && /tmp/pin/bin/pip install pin==4.1.0
#   tests/reference/unseen_contacts.sh          # from the workspace root
#
#   tests/reference/unseen_contacts.sh --derivatives
#
# With --derivatives the fixtures are Pinocchio's derivatives of its constrained dynamics
# (manifold_pinocchio.py, into /tmp/kane-manifold, 20 states) and the test is
# tests/derivatives.rs's ignored `unseen_manifold_derivatives_match_pinocchio`.
#
# Environment: PYTHON (with Pinocchio 4.1.0; bench/peers/.venv's if there, else /tmp/pin's),
# ROBOTS (example-robot-data's robots directory), OUT (/tmp/kane-contacts), STATES (100).
set -euo pipefail
cd "$(dirname "$0")/../.."
if [[ -z "${PYTHON:-}" ]]; then
    PYTHON=/tmp/pin/bin/python
    [[ -x bench/peers/.venv/bin/python ]] && PYTHON=bench/peers/.venv/bin/python
fi
ROBOTS=${ROBOTS:-/tmp/erd/lib/python3.11/site-packages/cmeel.prefix/share/example-robot-data/robots}
SCRIPT=contacts_pinocchio.py TEST=(contacts unseen_contact_sets_match_pinocchio) FIXTURES=KANE_CONTACT_FIXTURES
if [[ "${1:-}" == --derivatives ]]; then
    SCRIPT=manifold_pinocchio.py TEST=(derivatives unseen_manifold_derivatives_match_pinocchio)
    FIXTURES=KANE_MANIFOLD_FIXTURES OUT=${OUT:-/tmp/kane-manifold} STATES=${STATES:-20}
elif [[ -n "${1:-}" ]]; then
    echo "usage: $0 [--derivatives]" >&2
    exit 2
fi
OUT=${OUT:-/tmp/kane-contacts}
STATES=${STATES:-100}

# name, URDF under $ROBOTS, contacts (every set floating).
SETS="
talos_two_soles talos_data/robots/talos_reduced.urdf left_sole_link:6d,right_sole_link:6d
talos_one_sole_one_hand talos_data/robots/talos_reduced.urdf left_sole_link:6d,gripper_right_base_link
g1_two_soles g1_description/urdf/g1_29dof_rev_1_0.urdf left_ankle_roll_link:6d,right_ankle_roll_link:6d
anymal_three_feet anymal_b_simple_description/robots/anymal.urdf LF_FOOT,RF_FOOT,LH_FOOT
anymal_c_four_feet anymal_c_simple_description/urdf/anymal.urdf LF_FOOT,RF_FOOT,LH_FOOT,RH_FOOT
hyq_four_feet hyq_description/robots/hyq_no_sensors.urdf lf_foot,rf_foot,lh_foot,rh_foot
a1_four_feet a1_description/urdf/a1.urdf FR_foot,FL_foot,RR_foot,RL_foot
go1_trot_pair go1_description/urdf/go1.urdf FR_foot,RL_foot
b1z1_feet_and_gripper b1_description/urdf/b1-z1.urdf FR_foot,FL_foot,RR_foot,RL_foot
bolt_two_feet bolt_description/robots/bolt.urdf FL_FOOT,FR_FOOT
laikago_three_feet laikago_description/urdf/laikago.urdf FR_foot,FL_foot,RR_foot
"
mkdir -p "$OUT"
rm -f "$OUT/manifest.tsv"
while read -r name urdf contacts; do
    [[ -z "$name" ]] && continue
    "$PYTHON" "tests/reference/$SCRIPT" --urdf "$ROBOTS/$urdf" --name "$name" --floating \
        --contacts "$contacts" --out "$OUT" --states "$STATES"
done <<< "$SETS"
env "$FIXTURES=$OUT" cargo test -q -p kane-tests --test "${TEST[0]}" "${TEST[1]}" -- --ignored --nocapture
