#!/bin/bash
# `make package` (issue 16 item 2): cpack builds a .deb whose contents are the executables, the
# profiles, the data, the Python module and the four systemd template units, with library
# dependencies from dpkg-shlibdeps and units that read /etc/hector/%i.env and restart on failure.
# Usage: package_test.sh BUILD_DIR PYTHON_MODULE(ON|OFF)
set -euo pipefail
build=$1
python=${2:-ON}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
(cd "$build" && cpack -G DEB -B "$out" > "$out/cpack.log" 2>&1) || { cat "$out/cpack.log"; exit 1; }
deb=$(ls "$out"/hector_*_amd64.deb)
list=$(dpkg-deb -c "$deb" | awk '{print $6}')
fail=0
for f in ./usr/bin/hector ./usr/bin/hector-trim ./usr/bin/hector-engine ./usr/bin/hector-emissions \
         ./usr/bin/hector-orchestrator ./usr/share/hector/profiles/localhost.xml \
         ./usr/share/hector/profiles/discovery-server.xml ./usr/share/hector/profiles/secure-localhost.xml \
         ./usr/share/hector/profiles/secure-lan.xml ./usr/share/hector/data/missions/patm.textproto \
         ./usr/lib/systemd/system/hector-trim@.service ./usr/lib/systemd/system/hector-orchestrator@.service; do
  grep -qxF "$f" <<< "$list" || { echo "missing in the package: $f"; fail=1; }
done
if [ "$python" = ON ]; then
  grep -q "dist-packages/hector\..*\.so$" <<< "$list" || { echo "missing: the Python module"; fail=1; }
fi
depends=$(dpkg-deb -f "$deb" Depends)
for d in libfastrtps2.9 libprotobuf32 libsqlite3-0; do
  grep -q "$d" <<< "$depends" || { echo "Depends lacks $d: $depends"; fail=1; }
done
unit=$(dpkg-deb --fsys-tarfile "$deb" | tar -xO ./usr/lib/systemd/system/hector-orchestrator@.service)
for line in "EnvironmentFile=/etc/hector/%i.env" "Restart=on-failure" "KillSignal=SIGTERM" \
            "TimeoutStopSec=30" "StateDirectory=hector/%i" "ExecStartPre=-/usr/bin/fastdds shm clean"; do
  grep -qxF "$line" <<< "$unit" || { echo "hector-orchestrator@.service lacks: $line"; fail=1; }
done
[ "$fail" = 0 ] && echo "package ok: $(basename "$deb"), $(wc -l <<< "$list") entries"
exit "$fail"
