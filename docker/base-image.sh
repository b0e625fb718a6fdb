#!/usr/bin/env bash
# Makes the local Debian 12 base image of the Skein images, without a registry:
#   debootstrap --variant=minbase bookworm, slimmed (no apt lists or caches, no man pages, no
#   locales, no docs but the copyright files, and a dpkg filter that keeps later installs as
#   slim), then imported into podman.
#
#   docker/base-image.sh [IMAGE]      default IMAGE: localhost/debian:12
#
# The image is a cache: when it exists already, nothing is done (podman rmi IMAGE makes it
# again). Root. Takes about half a minute to 2.5 minutes, most of it debootstrap's downloads.
# Environment: SKEIN_DEBIAN_MIRROR (default http://deb.debian.org/debian).
set -euo pipefail

image="${1:-localhost/debian:12}"
mirror="${SKEIN_DEBIAN_MIRROR:-http://deb.debian.org/debian}"
die() {
  echo "base-image: $*" >&2
  exit 1
}

command -v podman >/dev/null || die "podman not found (Debian package podman; ./skein installs it)"
if podman image exists "${image}"; then
  echo "base-image: ${image} exists (cached); podman rmi ${image} to make it again"
  exit 0
fi
[[ "$(id -u)" == 0 ]] || die "debootstrap needs root"
command -v debootstrap >/dev/null || die "debootstrap not found (Debian package debootstrap)"

work="$(mktemp -d "${TMPDIR:-/var/tmp}/skein-base.XXXXXX")"
trap 'rm -rf "${work}"' EXIT
root="${work}/root"
echo "base-image: debootstrap --variant=minbase bookworm ${root} ${mirror}"
if ! debootstrap --variant=minbase bookworm "${root}" "${mirror}" >"${work}/debootstrap.log" 2>&1; then
  tail -n 20 "${work}/debootstrap.log" >&2
  die "debootstrap failed (log above)"
fi

# Slim, as Debian's own -slim images are.
cat >"${root}/etc/dpkg/dpkg.cfg.d/skein-slim" <<'CFG'
path-exclude /usr/share/doc/*
path-include /usr/share/doc/*/copyright
path-exclude /usr/share/man/*
path-exclude /usr/share/info/*
path-exclude /usr/share/locale/*
path-include /usr/share/locale/locale.alias
path-exclude /usr/share/lintian/*
CFG
cat >"${root}/etc/apt/apt.conf.d/docker-clean" <<'CFG'
DPkg::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/*.bin || true"; };
APT::Update::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/*.bin || true"; };
Dir::Cache::pkgcache ""; Dir::Cache::srcpkgcache "";
CFG
rm -rf "${root}"/var/cache/apt/* "${root}"/var/lib/apt/lists/* "${root}"/usr/share/man/* \
  "${root}"/usr/share/info/* "${root}"/usr/share/lintian/* "${root}"/var/log/*
# Packages whose scripts link into man1 (openjdk's update-alternatives, for fastddsgen) need
# the folder, even though dpkg leaves the pages out.
mkdir -p "${root}/usr/share/man/man1"
find "${root}/usr/share/locale" -mindepth 1 -maxdepth 1 ! -name locale.alias -exec rm -rf {} +
find "${root}/usr/share/doc" -mindepth 1 ! -name copyright ! -type d -delete
tar -C "${root}" -c . | podman import --quiet --message "skein base: debootstrap minbase bookworm" - "${image}" >/dev/null
echo "base-image: ${image} made ($(podman image inspect --format '{{.Size}}' "${image}") bytes)"
