#!/usr/bin/env bash
# Builds the documentation site into site/ with `mkdocs build --strict` (mkdocs.yml): any
# warning fails the build, among them a worked example whose code raises, a broken link
# and a docstring mkdocstrings cannot render.
#
#   scripts/build_docs.sh            # install what is missing, then build
#   scripts/build_docs.sh --no-install
#
# Where bogie_rs is already installed (e.g. after `pip install ".[test]"` or an editable
# install), only the packages of the `docs` extra are installed, read from pyproject.toml,
# so the installed bogie_rs (editable or not) is kept; otherwise `pip install ".[docs]"`
# builds and installs bogie_rs with them (needs a Rust toolchain).
set -euo pipefail
cd "$(dirname "$0")/.."

install=1
for arg in "$@"; do
    case "$arg" in
        --no-install) install=0 ;;
        *) echo "usage: $0 [--no-install]" >&2; exit 2 ;;
    esac
done

if [ "$install" = 1 ]; then
    if python3 -c "import bogie_rs" 2>/dev/null; then
        echo "== bogie_rs is installed; installing the docs extra's packages"
        mapfile -t packages < <(python3 - <<'PY'
import sys
if sys.version_info >= (3, 11):
    import tomllib
else:
    import tomli as tomllib
with open("pyproject.toml", "rb") as f:
    print("\n".join(tomllib.load(f)["project"]["optional-dependencies"]["docs"]))
PY
)
        python3 -m pip install -q "${packages[@]}"
    else
        echo "== installing bogie_rs with the docs extra"
        python3 -m pip install -q ".[docs]"
    fi
fi

python3 -c 'import bogie_rs; print("== bogie_rs", bogie_rs.__version__, "from", bogie_rs.__file__)'
# The maintainers' notice about a future MkDocs 2 is not a warning about this site.
export NO_MKDOCS_2_WARNING=1
TIMEFORMAT='== site/ built in %R s (wall)'
time python3 -m mkdocs build --strict --site-dir site
