#!/usr/bin/env bash
# The Debian package and what the container image relies on: builds the .deb with CPack from the
# build tree, checks its Depends (computed by dpkg-shlibdeps) with dpkg-deb -I, unpacks it into a
# temporary root (dpkg -x) and runs the binary from there as an unprivileged user (what the
# image's ENTRYPOINT does), checks the man page and bash completion, and checks that the
# Dockerfile's runtime stage installs nothing but the .deb.
# Usage: deb_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 source=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0 failed=0
check() {  # check DESCRIPTION COMMAND...
  local what=$1; shift
  if "$@" >"$tmp/out" 2>&1; then passed=$((passed + 1)); echo "ok: $what"
  else failed=$((failed + 1)); echo "FAILED: $what"; sed 's/^/    /' "$tmp/out"; fi
}

(cd "$build" && cpack -G DEB -B "$tmp/package" >/dev/null)
deb=$(ls "$tmp"/package/skinbake_*_amd64.deb)
version=$(grep -m1 -oP 'project\(skinbake VERSION \K[0-9.]+' "$source/CMakeLists.txt")
dpkg-deb -I "$deb" >"$tmp/info"
check "package version is the project's ($version)" grep -q "^ Version: $version$" "$tmp/info"
check "Depends names the linked libraries (dpkg-shlibdeps)" \
  grep -qE '^ Depends: .*libassimp5.*libopenimageio2\.4' "$tmp/info"
check "Depends names the dlopen()ed GL libraries" grep -qE '^ Depends: .*libegl1.*libosmesa6' "$tmp/info"
check "it has a description" grep -q '^ Description: headless batch baker' "$tmp/info"

dpkg -x "$deb" "$tmp/root"
chmod -R a+rX "$tmp"
bin=$tmp/root/usr/bin/skinbake
nobody() { setpriv --reuid=65534 --regid=65534 --clear-groups env HOME=/tmp "$@"; }
check "--version from the unpacked root" bash -c "[ \"\$('$bin' --version)\" = '$version' ]"
check "info on the example, unprivileged" nobody "$bin" info "$source/examples/tube/tube.gltf"
check "bake on the example, unprivileged" nobody "$bin" bake "$source/examples/tube/tube.gltf" \
  /tmp/skinbake-deb-test-$$.pc2 --frames 0-3 --quiet
rm -f /tmp/skinbake-deb-test-$$.pc2 /tmp/skinbake-deb-test-$$.pc2.json
# The image codec module (OpenImageIO) is found where the package installs it, not in the build.
check "render loads the packaged image codec module" bash -c "LD_DEBUG=files '$bin' render \
  '$source/examples/tube/tube.gltf' '$tmp/frames' --frames 0 --size 32x32 --quiet 2>'$tmp/trace' \
  && grep -q 'file=$tmp/root/usr/lib/.*libskinbake_image_codec.so .*dynamically loaded' '$tmp/trace' \
  && test -s '$tmp/frames/frame_0000.png'"
check "man page with one section per subcommand" \
  bash -c "grep -q '^\.SH SUBCOMMANDS' '$tmp/root/usr/share/man/man1/skinbake.1' && grep -q '^\.SS render' '$tmp/root/usr/share/man/man1/skinbake.1'"
check "copyright notes" test -s "$tmp/root/usr/share/doc/skinbake/copyright"
completion=$tmp/root/usr/share/bash-completion/completions/skinbake
complete_words() {  # complete_words WORD... : what completing the last word offers
  bash -c "source '$completion'; COMP_WORDS=($*); COMP_CWORD=$(($# - 1)); _skinbake; echo \"\${COMPREPLY[*]}\""
}
check "completion of a subcommand" bash -c "[ \"\$($(declare -f complete_words); completion='$completion' complete_words skinbake ren)\" = render ]"
check "completion of bake options" bash -c "$(declare -f complete_words); completion='$completion'; complete_words skinbake bake --skin | grep -q -- '--skinner --skinning'"

# The runtime stage: every apt-get install line installs only the package built by the build stage.
runtime=$(awk '/^FROM .* AS runtime/{on=1} on' "$source/packaging/Dockerfile")
check "the Dockerfile has a runtime stage with ENTRYPOINT skinbake" \
  bash -c "grep -q 'ENTRYPOINT \[\"skinbake\"\]' <<<'$runtime' && grep -q '^USER ' <<<'$runtime'"
check "the runtime stage installs nothing but the .deb" bash -c \
  "grep -o 'apt-get install[^&]*' <<<'$runtime' | sed 's/apt-get install//' | tr ' ' '\n' | grep -v '^-' | grep -v '^\$' | grep -v '^\\\\\$' | grep -qvx '/tmp/skinbake_\*.deb' && exit 1 || exit 0"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
