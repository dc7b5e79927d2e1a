#!/usr/bin/env bash
# Create a private Python venv holding Mitsuba 3 for the opt-in validation.
#
#   setup_mitsuba.sh VENV_DIR
#
# Idempotent: re-running with an existing, working venv does nothing but say so.
# Never touches the system Python. Also checks for the LLVM shared library that
# Mitsuba's llvm_* variants JIT against (the custom Schlick BSDF in Python needs a
# JIT variant, so the scalar variants are not an option).
set -euo pipefail

# Versions this validation was tested with; bump together and re-run the validation.
MITSUBA_VERSION="3.9.1"
NUMPY_SPEC="numpy<3"

if [[ $# -ne 1 ]]; then
    echo "usage: $0 VENV_DIR" >&2
    exit 2
fi
VENV_DIR="$1"

# --- LLVM ---------------------------------------------------------------------
# Dr.Jit loads libLLVM at run time via dlopen; Debian 12 ships it as libllvm19.
# render_mitsuba.py finds it the same way (or honours DRJIT_LIBLLVM_PATH).
llvm_lib=""
for cand in "${DRJIT_LIBLLVM_PATH:-}" \
            /usr/lib/x86_64-linux-gnu/libLLVM.so.19.1 \
            /usr/lib/x86_64-linux-gnu/libLLVM-19.so \
            /usr/lib/x86_64-linux-gnu/libLLVM-19.so.1; do
    if [[ -n "$cand" && -e "$cand" ]]; then llvm_lib="$cand"; break; fi
done
if [[ -z "$llvm_lib" ]]; then
    echo "setup_mitsuba: libLLVM 19 not found. Install it with:" >&2
    echo "    apt-get install -y libllvm19" >&2
    echo "(or point DRJIT_LIBLLVM_PATH at another libLLVM shared library)" >&2
    exit 1
fi
echo "setup_mitsuba: LLVM library: $llvm_lib"

# --- venv -----------------------------------------------------------------------
PY="$VENV_DIR/bin/python"
if [[ ! -x "$PY" ]]; then
    echo "setup_mitsuba: creating venv $VENV_DIR"
    python3 -m venv "$VENV_DIR"
else
    echo "setup_mitsuba: venv $VENV_DIR exists"
fi

have=$("$PY" - <<'EOF' 2>/dev/null || true
import importlib.metadata as m
try:
    import numpy  # noqa: F401
    print(m.version("mitsuba"))
except Exception:
    pass
EOF
)
if [[ "$have" == "$MITSUBA_VERSION" ]]; then
    echo "setup_mitsuba: mitsuba $have and numpy already installed; nothing to do"
else
    echo "setup_mitsuba: installing mitsuba==$MITSUBA_VERSION and numpy (found: '${have:-none}')"
    "$PY" -m pip install --quiet --disable-pip-version-check \
        "mitsuba==$MITSUBA_VERSION" "$NUMPY_SPEC"
fi

# Prove the JIT variant actually starts (catches a broken LLVM before a long render).
DRJIT_LIBLLVM_PATH="$llvm_lib" "$PY" -c \
    'import mitsuba as mi; mi.set_variant("llvm_ad_rgb"); print("setup_mitsuba: mitsuba", mi.__version__, "variant", mi.variant(), "OK")'
