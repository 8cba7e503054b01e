# The frames of ../shared/testdata/xbus/peer-vectors.txt as hex, one frame a line, for
# tests/golden/peer-vectors.xbus (scripts/regress.sh --rebuild; plain POSIX awk: mawk or gawk).
# In this order:
#   A  every "bytes (N): …" line (the MTi-300 captures and the library's frames, the cut one too)
#   B  the vendor example's TX/RX frames (MTi-G-710)
#   D  the Rust crate's STD_MSG, its MTData2 payload SEQ_WIRE_BYTES framed as MID 0x36, then its
#      negative frames (bad preamble, bad checksum, cut, oversize length) last
function hexrun(s) {
  if (match(s, /(FA|F0) FF( [0-9A-F][0-9A-F])+/)) return substr(s, RSTART, RLENGTH)
  return ""
}
/^# SECTION / { section = substr($0, 11, 1); wire = 0; next }
/^####/ { wire = 0; next }
/^bytes \(/ { sub(/^bytes \([0-9]+\): /, ""); sub(/[ \t\r]+$/, ""); print; next }
section == "B" && /^(TX|RX) / { h = hexrun($0); if (h != "") print h; next }
section == "D" && /SEQ_WIRE_BYTES/ { wire = 1; next }
section == "D" && wire && /^ +[0-9A-F][0-9A-F]( [0-9A-F][0-9A-F])+/ {
  match($0, /[0-9A-F][0-9A-F]( [0-9A-F][0-9A-F])+/)
  payload = payload (payload == "" ? "" : " ") substr($0, RSTART, RLENGTH)
  next
}
section == "D" && /->/ {
  h = hexrun($0)
  if (h == "") next
  if ($0 ~ /STD_MSG/) print h; else negatives = negatives h "\n"
  next
}
END {
  if (payload != "") {
    n = split(payload, b, " ")
    sum = 255 + 54 + n
    for (i = 1; i <= n; i++) sum += hexval(b[i])
    printf "FA FF 36 %02X %s %02X\n", n, payload, (256 - sum % 256) % 256
  }
  printf "%s", negatives
}
function hexval(h,   d) {
  d = "0123456789ABCDEF"
  return (index(d, substr(h, 1, 1)) - 1) * 16 + index(d, substr(h, 2, 1)) - 1
}
