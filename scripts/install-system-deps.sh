#!/usr/bin/env bash
# Installs the Debian packages the test-suite uses (headless Chromium for the browser test).
# Without root or apt-get it only says what is missing: the browser test then skips with the reason.
set -u
if command -v chromium >/dev/null 2>&1 || command -v chromium-browser >/dev/null 2>&1; then
  exit 0
fi
if [ "$(id -u)" = "0" ] && command -v apt-get >/dev/null 2>&1; then
  echo "installing Debian package chromium (for the browser test)..."
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq >/dev/null && apt-get install -y -qq chromium >/dev/null || {
    echo "could not install chromium; the browser test will skip" >&2
    exit 0
  }
else
  echo "chromium is not installed and this is not a root Debian machine: the browser test will skip" >&2
fi
