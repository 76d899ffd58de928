#!/usr/bin/env bash
# Dependency check: every file the build and the built programs use from outside the
# source and build trees must come from a Debian package that bootstrap installs, or that one
# of those packages pulls in (the Depends/PreDepends closure). A header left on this machine by
# some other package, or by hand, is exactly what broke a newcomer's first build once; this
# turns it into a CI failure that names the file and its package.
#
#   scripts/check-deps.sh BUILD_DIR PACKAGE...
#
# BUILD_DIR must be a Ninja build. What is checked:
#   - every header the compiler read (`ninja -t deps`) and every source it compiled;
#   - every file CMake read while configuring (package config files, modules) and every tool
#     or library it recorded in CMakeCache.txt;
#   - every shared library the built executables load (`ldd`), and, when lodview was built and
#     LODLAB_DEPS_RUN_VIEWER is not 0, the ones a headless lodview frame opens at run time
#     (`LD_DEBUG=files`: the EGL/OSMesa drivers are dlopen()ed, so ldd cannot see them).
# Each file is mapped to its package with `dpkg -S` (through links, and across Debian's merged
# /usr). Exit 0 when all is declared, 1 with one line per offending file otherwise, 2 on misuse.
set -euo pipefail

if [ $# -lt 2 ] || [ ! -f "$1/build.ninja" ]; then
    echo "usage: $0 NINJA_BUILD_DIR PACKAGE..." >&2
    exit 2
fi
build=$(cd "$1" && pwd)
shift
declared=("$@")
source_dir=$(sed -n 's/^CMAKE_HOME_DIRECTORY:INTERNAL=//p' "$build/CMakeCache.txt")
[ -n "$source_dir" ] || { echo "$build: not a CMake build directory" >&2; exit 2; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# ---- 1. the files ------------------------------------------------------------------------
{
    # headers (and sources) of every object, as the compiler reported them
    ninja -C "$build" -t deps | awk '/^    \// { print $1 }'
    # sources compiled from outside the tree (ImGui's backends live under /usr/share/doc)
    if [ -f "$build/compile_commands.json" ]; then
        sed -n 's/^ *"file": "\(.*\)",\{0,1\}$/\1/p' "$build/compile_commands.json"
    fi
    # what CMake read to configure the build: package config files, find modules
    awk '/^build build.ninja: RERUN_CMAKE/ { for (i = 5; i <= NF; ++i) print $i }' "$build/build.ninja"
    # tools and libraries CMake found
    sed -n 's/^[A-Za-z0-9_.+-]*:FILEPATH=\(\/.*\)$/\1/p' "$build/CMakeCache.txt"
    # shared libraries of the built executables
    for exe in "$build"/*; do
        [ -f "$exe" ] && [ -x "$exe" ] && [ "$(head -c 4 "$exe" | od -An -c | tr -d ' ')" = '177ELF' ] || continue
        ldd "$exe" 2>/dev/null | awk '$2 == "=>" && $3 ~ /^\// { print $3 } $1 ~ /^\// { print $1 }'
    done
    # libraries opened at run time by a headless frame (GL drivers)
    if [ -x "$build/lodview" ] && [ "${LODLAB_DEPS_RUN_VIEWER:-1}" != 0 ]; then
        LD_DEBUG=files timeout 60 "$build/lodview" --headless --mesh "$source_dir/assets/cow.off" --size 32x24 \
            --out "$work/frame.png" 2>&1 >/dev/null | sed -n 's/.*calling init: \(\/.*\)$/\1/p' || true
    fi
} | sed 's|//*|/|g' | sort -u | while IFS= read -r path; do
    case "$path" in /*) ;; *) path="$build/$path" ;; esac # ninja's paths are relative to the build
    [ -e "$path" ] || continue
    case "$path" in "$source_dir"/* | "$build"/*) continue ;; esac
    real=$(realpath -e "$path" 2>/dev/null || echo "$path")
    case "$real" in "$source_dir"/* | "$build"/*) continue ;; esac
    # dpkg knows each file under the name its package shipped it as: try the path, its target,
    # and both with the merged-/usr prefix swapped
    for candidate in "$path" "$real"; do
        printf '%s\t%s\n' "$candidate" "$path"
        case "$candidate" in
        /usr/lib/* | /usr/lib64/* | /usr/bin/* | /usr/sbin/*) printf '%s\t%s\n' "${candidate#/usr}" "$path" ;;
        /lib/* | /lib64/* | /bin/* | /sbin/*) printf '%s\t%s\n' "/usr$candidate" "$path" ;;
        esac
    done
done | sort -u >"$work/candidates"
cut -f2 "$work/candidates" | sort -u >"$work/files"

# ---- 2. their packages ---------------------------------------------------------------------
# dpkg -S prints "pkg[:arch][, pkg...]: /path" for each owned path and complains about the rest
cut -f1 "$work/candidates" | sort -u | xargs -d '\n' dpkg-query -S 2>/dev/null |
    awk '{ i = index($0, ": /"); if (i) print substr($0, i + 2) "\t" substr($0, 1, i - 1) }' |
    sort -t "$(printf '\t')" -k1,1 >"$work/owned" || true
# origin file -> owning package, one line each
sort -t "$(printf '\t')" -k1,1 "$work/candidates" | join -t "$(printf '\t')" - "$work/owned" |
    awk -F '\t' '{ n = split($3, p, /, */); for (k = 1; k <= n; ++k) { sub(/:.*/, "", p[k]); print $2 "\t" p[k] } }' |
    sort -u >"$work/owners"

# ---- 3. the declared closure ----------------------------------------------------------------
# The declared packages and everything their Depends and Pre-Depends pull in, followed through
# alternatives ("a | b": both) and virtual packages (their providers), read from dpkg's own
# database of what is installed: the same closure `apt-cache depends --recurse` gives for these
# packages, with no need for apt's lists.
dpkg-query -W -f='${Package}\t${Provides}\t${Pre-Depends}, ${Depends}\n' |
    awk -F '\t' -v roots="${declared[*]}" '
    function clean(name) { sub(/^ +/, "", name); sub(/[ (].*/, "", name); sub(/:.*/, "", name); return name }
    {
        n = split($2, prov, ","); for (k = 1; k <= n; ++k) { v = clean(prov[k]); if (v != "") provides[v] = provides[v] " " $1 }
        deps[$1] = $3; installed[$1] = 1
    }
    END {
        m = split(roots, queue, " "); for (k = 1; k <= m; ++k) seen[queue[k]] = 1
        for (head = 1; head <= m; ++head) {
            p = queue[head]
            nd = split(deps[p], alt, /[,|]/)
            for (k = 1; k <= nd; ++k) {
                d = clean(alt[k]); if (d == "") continue
                targets = (d in installed ? d : "") (d in provides ? provides[d] : "")
                nt = split(targets, t, " ")
                for (q = 1; q <= nt; ++q) if (!(t[q] in seen)) { seen[t[q]] = 1; queue[++m] = t[q] }
            }
        }
        for (p in seen) print p
    }' | sort -u >"$work/closure"

# ---- 4. the verdict ----------------------------------------------------------------------------
awk -F '\t' -v declared="${#declared[@]}" '
    FILENAME == ARGV[1] { closure[$1] = 1; packages++; next }
    FILENAME == ARGV[2] { owners[$1] = owners[$1] (owners[$1] == "" ? "" : ",") $2
                          if ($2 in closure) good[$1] = 1; next }
    {
        checked++
        if (!($1 in owners)) { print "check-deps: " $1 ": not from any Debian package (installed by hand?)"; bad++ }
        else if (!($1 in good)) {
            print "check-deps: " $1 ": from package " owners[$1] ", which bootstrap neither installs nor pulls in"; bad++
        }
    }
    END {
        if (bad) exit 1
        printf "check-deps: %d files from outside the tree, all from the %d packages that bootstrap'"'"'s %d install\n", \
            checked, packages, declared
    }' "$work/closure" "$work/owners" "$work/files"
