#!/usr/bin/env bash
# The catalogue on Debian's Mesa 25.0.7 (bookworm-backports, the Mesa Debian 13 ships), without
# installing it:
#   tools/mesa_next.sh [--no-fetch] [SCENES...]   (tools/run mesa-next builds glint first)
#   tools/mesa_next.sh env CMD [ARGS...]          run CMD on the unpacked Mesa (unpacked already)
# Everything lives in build/mesa-next/: apt's state for a private bookworm-backports source (apt/),
# the downloaded .debs (debs/), their `dpkg -x` root (root/), the glvnd and Vulkan manifests that
# name the unpacked libraries (manifests/) and the runs' JSON (results/). The system's packages,
# apt sources and lists stay as they were. A second run reuses the root and reaches no network.
#
# The package set is what the roots below need beyond what this system has installed: apt's
# simulated install of the roots against the dpkg status (the packages it would upgrade or add),
# kept to the roots' own dependency closure (not the installed packages that only follow the
# roots' version, such as libglx-mesa0).
#
# Glint is pointed at the root by library paths alone (LD_LIBRARY_PATH for libOSMesa.so.8,
# libgallium and libgbm; __EGL_VENDOR_LIBRARY_FILENAMES for glvnd's libEGL; LIBGL_DRIVERS_PATH,
# GBM_BACKENDS_PATH; GLINT_LAVAPIPE_ICD for zink), and a path that misses falls back to the
# installed Mesa 22.3.6 without a word: GLINT_EXPECT_GL_VERSION makes every glint context refuse
# (exit 3) a GL_VERSION that is not Mesa 25.0.7.
#
# Expectations: suite/expectations/mesa-25/<backend>.toml replaces suite/expectations/<backend>.toml
# (glint check --expectations-dir); each is a delta over that 22.3 file (base = "../<backend>.toml"):
# its [[removed]] tables name the 22.3 entries Mesa 25 does not need, with the fix cited, and its own
# entries are Mesa 25's (README.md, "Mesa 25.0.7"). The removals that no entry of the delta restates
# are printed before the run: the run then shows them to pass on 25.0.7 (or to meet another entry).
#
# Exit status: 0 every check passed or met its expectation; 1 a check failed; 2 bad usage;
# 3 Mesa 25.0.7 is not here and could not be fetched (no network, archive unreachable, --no-fetch).
set -euo pipefail
# Paths are absolute: `env CMD` runs in the caller's directory, SCENES are the caller's.
root=$(cd "$(dirname "$0")/.." && pwd)
readonly root
readonly dir=$root/build/mesa-next
readonly mesa_version=25.0.7-2~bpo12+1
readonly expect_gl="Mesa 25.0.7"
readonly source_line="deb [signed-by=/usr/share/keyrings/debian-archive-keyring.gpg] http://deb.debian.org/debian bookworm-backports main"
# What glint's backends load: OSMesa, EGL's Mesa vendor library (it pulls mesa-libgallium and
# libgbm1), the DRI loader stubs, and lavapipe for zink-lavapipe.
readonly roots=(libosmesa6 libegl-mesa0 libgl1-mesa-dri libgbm1 mesa-vulkan-drivers)
readonly backends=(osmesa osmesa-softpipe egl-llvmpipe egl-softpipe zink-lavapipe)
readonly glint=${GLINT:-$root/build/default/tools/glint}
readonly lib=$dir/root/usr/lib/x86_64-linux-gnu

unavailable() {
  echo "mesa-next: $*" >&2
  exit 3
}

apt_opts() {
  local a=$dir/apt
  echo -o "Dir::Etc::SourceList=$a/sources.list" -o Dir::Etc::SourceParts=/dev/null \
       -o "Dir::State::Lists=$a/lists" -o "Dir::Cache=$a/cache" -o Debug::NoLocking=1 \
       -o "APT::Sandbox::User=$(id -un)"
}

# Fetches and unpacks the package set into $dir/root unless the stamp says it is there.
unpack() {
  local stamp=$dir/root/.glint-packages
  if [[ -f $stamp ]] && grep -qx "libosmesa6 $mesa_version" "$stamp"; then return; fi
  local opts
  read -ra opts <<<"$(apt_opts)"
  mkdir -p "$dir/apt/lists/partial" "$dir/apt/cache/archives/partial" "$dir/debs"
  echo "$source_line" >"$dir/apt/sources.list"
  echo "mesa-next: apt-get update (bookworm-backports, private state in $dir/apt)" >&2
  if ! apt-get "${opts[@]}" -qq update >"$dir/apt/update.log" 2>&1 ||
     grep -qE '^(W|E): (Failed|Some index files failed)' "$dir/apt/update.log"; then
    cat "$dir/apt/update.log" >&2
    unavailable "cannot reach bookworm-backports at deb.debian.org (apt-get update above); Mesa $mesa_version is not unpacked"
  fi
  local got
  got=$(apt-cache "${opts[@]}" policy libosmesa6 | awk '/Candidate:/ {print $2}')
  [[ $got == "$mesa_version" ]] ||
    unavailable "bookworm-backports offers libosmesa6 $got, not $mesa_version (update mesa_version in $0)"
  # What the simulated install would bring in, within the roots' dependency closure.
  local closure wanted=()
  closure=$(apt-cache "${opts[@]}" depends --recurse --no-recommends --no-suggests --no-conflicts \
              --no-breaks --no-replaces --no-enhances "${roots[@]}" | grep -v '^ ' | sort -u)
  while read -r pkg ver; do
    grep -qx "$pkg" <<<"$closure" && wanted+=("$pkg=$ver")
  done < <(apt-get "${opts[@]}" -s install "${roots[@]}" 2>/dev/null |
           sed -nE 's/^Inst ([^ ]+) (\[[^]]*\] )?\(([^ ]+) .*/\1 \3/p')
  ((${#wanted[@]})) || unavailable "apt resolved no packages for ${roots[*]}"
  echo "mesa-next: downloading ${wanted[*]}" >&2
  rm -f "$dir"/debs/*.deb
  (cd "$dir/debs" && apt-get "${opts[@]}" -qq download "${wanted[@]}") ||
    unavailable "apt-get download failed for ${wanted[*]}"
  rm -rf "$dir/root.tmp"
  mkdir -p "$dir/root.tmp"
  local deb
  for deb in "$dir"/debs/*.deb; do dpkg-deb -x "$deb" "$dir/root.tmp"; done
  printf '%s\n' "${wanted[@]/=/ }" >"$dir/root.tmp/.glint-packages"
  rm -rf "$dir/root"
  mv "$dir/root.tmp" "$dir/root"
}

# The environment that points glint at the unpacked Mesa.
mesa_env() {
  [[ -f $lib/libOSMesa.so.8 && -f $lib/libEGL_mesa.so.0 ]] ||
    unavailable "Mesa $mesa_version is not unpacked in $dir/root (run tools/run mesa-next)"
  mkdir -p "$dir/manifests"
  # glvnd's vendor manifest and lavapipe's ICD, as the packages ship them but with the unpacked
  # library's absolute path (the shipped ones name a bare soname, which the installed 22.3.6 answers).
  sed "s|\"libEGL_mesa.so.0\"|\"$lib/libEGL_mesa.so.0\"|" "$dir/root/usr/share/glvnd/egl_vendor.d/50_mesa.json" \
    >"$dir/manifests/50_mesa.json"
  sed "s|\"libvulkan_lvp.so\"|\"$lib/libvulkan_lvp.so\"|" "$dir/root/usr/share/vulkan/icd.d/lvp_icd.json" \
    >"$dir/manifests/lvp_icd.json"
  grep -q "\"$lib/libEGL_mesa.so.0\"" "$dir/manifests/50_mesa.json" ||
    unavailable "50_mesa.json has no library_path \"libEGL_mesa.so.0\" to rewrite"
  grep -q "\"$lib/libvulkan_lvp.so\"" "$dir/manifests/lvp_icd.json" ||
    unavailable "lvp_icd.json has no library_path \"libvulkan_lvp.so\" to rewrite"
  export LD_LIBRARY_PATH=$lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
  export LIBGL_DRIVERS_PATH=$lib/dri
  export GBM_BACKENDS_PATH=$lib/gbm
  export __EGL_VENDOR_LIBRARY_FILENAMES=$dir/manifests/50_mesa.json
  export GLINT_LAVAPIPE_ICD=$dir/manifests/lvp_icd.json
  export GLINT_EXPECT_GL_VERSION=$expect_gl
}

# "scene [[kind]] framebuffer draw_path" of each [[removed]] table of a delta that no entry of the
# delta restates (an entry with its scene, framebuffer, draw, draw_path and backend).
removals() {
  awk 'function flush() {
         if (t == "removed") removed[n++] = s " [[" k "]] " fb " " d "|" s " " fb " " dm " " d " " be
         else if (t != "") added[s " " fb " " dm " " d " " be] = 1
       }
       /^\[\[/ {flush(); t = $0; gsub(/[][]/, "", t); s = ""; k = ""; fb = "any"; dm = "any"; d = "any"; be = "any"}
       /^(scene|kind|framebuffer|draw|draw_path|backend) *=/ {
         v = $0; sub(/^[^"]*"/, "", v); sub(/".*/, "", v); f = $1
         if (f == "scene") s = v; else if (f == "kind") k = v; else if (f == "framebuffer") fb = v
         else if (f == "draw") dm = v; else if (f == "draw_path") d = v; else be = v
       }
       END {flush(); for (i = 0; i < n; i++) { split(removed[i], r, "|"); if (!(r[2] in added)) print r[1] } }' "$1" | sort
}

if [[ ${1:-} == env ]]; then
  shift
  mesa_env
  exec "$@"
fi
fetch=1
if [[ ${1:-} == --no-fetch ]]; then fetch=0; shift; fi
scenes=("$@")
((${#scenes[@]})) || scenes=("$root/scenes")

t0=$(date +%s)
if ((fetch)); then unpack; fi
mesa_env
echo "mesa-next: $(cut -d' ' -f1,2 <"$dir/root/.glint-packages" | tr '\n' ' ')" >&2

for b in "${backends[@]}"; do
  dropped=$(removals "$root/suite/expectations/mesa-25/$b.toml")
  [[ -z $dropped ]] || sed "s|^|mesa-next: $b: a Mesa 22.3 expectation the 25.0.7 delta removes (must pass): |" <<<"$dropped"
done

mkdir -p "$dir/results"
status=0
rows=()
for b in "${backends[@]}"; do
  for fb in float rgba8; do
    json=$dir/results/$b.$fb.json
    rc=0
    rm -f "$json"
    "$glint" check "${scenes[@]}" --backend "$b" --framebuffer "$fb" --draw all \
      --expectations-dir "$root/suite/expectations/mesa-25" --json "$json" >"$dir/results/$b.$fb.log" 2>&1 || rc=$?
    if ((rc != 0 && rc != 1)) || [[ ! -f $json ]]; then
      tail -n 3 "$dir/results/$b.$fb.log" >&2
      rows+=("$(printf '%-16s %-6s exit %s, no verdicts (%s)' "$b" "$fb" "$rc" "$dir/results/$b.$fb.log")")
      status=1
      continue
    fi
    ((rc == 0)) || { status=1; grep -E '^(FAIL|XPASS-stale|BACKEND-ERROR|CRASH|TIMEOUT)' "$dir/results/$b.$fb.log" >&2 || true; }
    rows+=("$(jq -r --arg b "$b" --arg fb "$fb" --arg rc "$rc" \
      '"\($b | .+"                " | .[0:16]) \($fb | .+"      " | .[0:6]) exit \($rc)  " +
       ([.counts | to_entries[] | "\(.key) \(.value)"] | join(", ")) +
       "  [\(.scenes[0].gl.renderer); \(.scenes[0].gl.version)]"' "$json")")
  done
done
printf '%s\n' "${rows[@]}"
echo "mesa-next: $(($(date +%s) - t0)) s; JSON and logs in $dir/results/" >&2
exit $status
