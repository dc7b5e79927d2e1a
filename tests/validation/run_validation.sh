#!/usr/bin/env bash
# Opt-in validation of caustic against Mitsuba 3 (see README.md beside this file).
#
#   run_validation.sh VENV_DIR WORK_DIR CAUSTIC_EXR [-- CMD ARGS...]
#   run_validation.sh --self-test VENV_DIR WORK_DIR
#
# 1. sets up Mitsuba in VENV_DIR (setup_mitsuba.sh; quick when already there);
# 2. renders the Mitsuba reference WORK_DIR/mitsuba_ref.exr, or reuses it when it was
#    made with the same settings and the same render_mitsuba.py;
# 3. if a command follows `--`, runs it (it is expected to write CAUSTIC_EXR);
# 4. compares CAUSTIC_EXR with the reference block by block; report in WORK_DIR/report.
# Exit status is compare_blocks.py's: 0 pass, 1 fail, 2 bad input (or a setup failure).
#
# --self-test renders a second, independent Mitsuba image and checks that the
# comparison passes on it and fails on doctored copies.
#
# Reference quality: MITSUBA_SPP (default 256) x MITSUBA_PASSES (default 16), about
# 100 s on 2 cores. MITSUBA_SEED (default 1) picks the reference's seeds.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
self_test=0
if [[ "${1:-}" == "--self-test" ]]; then self_test=1; shift; fi
if [[ $self_test -eq 1 && $# -ne 2 ]] || [[ $self_test -eq 0 && $# -lt 3 ]]; then
    sed -n '4,5p' "$0" >&2
    exit 2
fi
venv="$1"; work="$2"
caustic_exr=""
if [[ $self_test -eq 0 ]]; then caustic_exr="$3"; shift 3; else shift 2; fi
if [[ $# -gt 0 ]]; then
    [[ "$1" == "--" ]] || { echo "run_validation: expected '--' before the render command, got '$1'" >&2; exit 2; }
    shift
fi

spp="${MITSUBA_SPP:-256}"
passes="${MITSUBA_PASSES:-16}"
seed="${MITSUBA_SEED:-1}"

"$here/setup_mitsuba.sh" "$venv" || exit 2
py="$venv/bin/python"
mkdir -p "$work"

# Render (or reuse) a Mitsuba image: the sidecar JSON records what made it.
reference() {  # OUT SEED
    local out="$1" s="$2"
    if [[ -f "$out" && -f "$out.json" ]] && "$py" - "$out.json" "$spp" "$passes" "$s" \
            "$here/render_mitsuba.py" <<'EOF'
import hashlib, json, sys
meta = json.load(open(sys.argv[1]))
want = {"spp_per_pass": int(sys.argv[2]), "passes": int(sys.argv[3]), "seed": int(sys.argv[4]),
        "render_script_sha256": hashlib.sha256(open(sys.argv[5], "rb").read()).hexdigest()}
sys.exit(0 if all(meta.get(k) == v for k, v in want.items()) else 1)
EOF
    then
        echo "run_validation: reusing $out ($passes x $spp spp, seed $s)"
    else
        echo "run_validation: rendering $out ($passes x $spp spp, seed $s)"
        "$py" "$here/render_mitsuba.py" --out "$out" --spp "$spp" --passes "$passes" --seed "$s" || exit 2
    fi
}

reference "$work/mitsuba_ref.exr" "$seed"

if [[ $self_test -eq 1 ]]; then
    reference "$work/mitsuba_ref_b.exr" "$((seed + 1))"
    exec "$py" "$here/compare_blocks.py" --self-test "$work/mitsuba_ref_b.exr" "$work/mitsuba_ref.exr" \
        --report "$work/self-test-report"
fi

if [[ $# -gt 0 ]]; then
    echo "run_validation: rendering caustic: $*"
    start=$SECONDS
    "$@" || { echo "run_validation: caustic render command failed" >&2; exit 2; }
    echo "run_validation: caustic render took $((SECONDS - start)) s"
fi
exec "$py" "$here/compare_blocks.py" "$caustic_exr" "$work/mitsuba_ref.exr" --report "$work/report"
