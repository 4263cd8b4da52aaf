#!/usr/bin/env bash
# Installs the Debian packages the project needs on a fresh machine:
#   (no argument)  headless Chromium (the browser test) and pdflatex (texlive-latex-base, the LaTeX test);
#   venv           python3-venv, when the system Python cannot create a virtual environment.
# Without root or apt-get it only says what is missing (the browser test then skips with the reason).
set -u
export DEBIAN_FRONTEND=noninteractive

can_apt() { [ "$(id -u)" = "0" ] && command -v apt-get >/dev/null 2>&1; }

install() {
  echo "installing Debian package(s) $* ..."
  apt-get update -qq >/dev/null && apt-get install -y -qq "$@" >/dev/null
}

if [ "${1:-}" = "venv" ]; then
  if can_apt; then
    version=$(python3 -c 'import sys; print(f"{sys.version_info[0]}.{sys.version_info[1]}")')
    install "python${version}-venv" || install python3-venv
    exit $?
  fi
  echo "python3 cannot create a virtual environment: install python3-venv (needs root)" >&2
  exit 1
fi

# (no argument): the browser test needs Chromium; the LaTeX test compiles the equations with pdflatex
missing=()
command -v chromium >/dev/null 2>&1 || command -v chromium-browser >/dev/null 2>&1 || missing+=(chromium)
command -v pdflatex >/dev/null 2>&1 || missing+=(texlive-latex-base)
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
if can_apt; then
  install "${missing[@]}" || echo "could not install ${missing[*]}; the browser / LaTeX tests will skip" >&2
else
  echo "${missing[*]} not installed and this is not a root Debian machine: the browser / LaTeX tests will skip" >&2
fi
exit 0
