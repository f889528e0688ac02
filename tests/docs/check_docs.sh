#!/usr/bin/env bash
# Fails when the user documentation reads like a work log or points at files that are not there.
#   tests/docs/check_docs.sh SOURCE_DIR
# Checked: README.md, CHANGELOG.md and docs/*.md under SOURCE_DIR.
# - Work-log references: "Session N", "this session", "(session", "for whoever", clock times in UTC (a diary's
#   "21:54-00:50 UTC"), first-person narrative ("we", "our", "my"), and references to files that live outside
#   the repository (MODEL.md, STYLE.md, the DEVELOPERS guide, absolute /work/ paths). History belongs in
#   CHANGELOG.md as dated entries, which may name dates but not sessions or clock times.
# - Relative markdown links and images ([text](path), ![alt](path), with or without #anchor) must name an
#   existing file or folder, relative to the file that holds the link; an anchor, in the same file or another
#   markdown file, must match one of that file's headings (GitHub's slugs).
set -uo pipefail
root=${1:?usage: check_docs.sh SOURCE_DIR}
[ -d "$root" ] || { echo "check_docs: no folder $root" >&2; exit 2; }
cd "$root" || exit 2

files=()
for f in README.md CHANGELOG.md docs/*.md; do [ -f "$f" ] && files+=("$f"); done
[ -f README.md ] || { echo "check_docs: $root has no README.md" >&2; exit 2; }

failures=0
fail() { echo "$1" >&2; failures=$((failures + 1)); }

worklog='(\bsessions? [0-9]+|\bthis session\b|\(session\b|\bfor whoever\b|[0-9]{1,2}:[0-9]{2}(:[0-9]{2})? *(-|–|to) *[0-9]{1,2}:[0-9]{2} *UTC|[0-9]{1,2}:[0-9]{2}(:[0-9]{2})? *UTC|\b(we|our|ours|my)\b|MODEL\.md|STYLE\.md|DEVELOPERS|/work/)'
for f in "${files[@]}"; do
    while IFS= read -r hit; do
        fail "$f:${hit%%:*}: work-log reference: ${hit#*:}"
    done < <(grep -nEi "$worklog" "$f")
done

# GitHub's heading slugs of a markdown file, one per line: lower case, punctuation dropped, spaces to hyphens
# (headings inside ``` fences are not headings).
slugs() {
    awk '/^```/ { fence = !fence; next } !fence && /^#+ / { sub(/^#+ +/, ""); print }' "$1" |
        LC_ALL=C tr '[:upper:]' '[:lower:]' | LC_ALL=C sed 's/[^a-z0-9 _-]//g; s/ /-/g'
}

for f in "${files[@]}"; do
    dir=$(dirname "$f")
    # Every (target) of a markdown link or image outside code spans and fences.
    while IFS=$'\t' read -r line target; do
        case "$target" in
            http://* | https://* | mailto:*) continue ;;
        esac
        path=${target%%#*}
        anchor=""
        [[ "$target" == *"#"* ]] && anchor=${target#*#}
        if [ -n "$path" ]; then
            resolved="$dir/$path"
            if [ ! -e "$resolved" ]; then
                fail "$f:$line: dead link: ($target) -> $resolved does not exist"
                continue
            fi
        else
            resolved=$f
        fi
        if [ -n "$anchor" ] && [[ "$resolved" == *.md ]] && ! slugs "$resolved" | grep -qxF -- "$anchor"; then
            fail "$f:$line: dead link: ($target): $resolved has no heading with the anchor #$anchor"
        fi
    done < <(awk '/^```/ { fence = !fence; next }
                  !fence {
                      s = $0; gsub(/`[^`]*`/, "", s)
                      while (match(s, /\]\([^) ]+\)/)) {
                          print NR "\t" substr(s, RSTART + 2, RLENGTH - 3)
                          s = substr(s, RSTART + RLENGTH)
                      }
                  }' "$f")
done

if [ "$failures" -gt 0 ]; then
    echo "check_docs: $failures problem(s) in README.md, CHANGELOG.md and docs/ under $root" >&2
    exit 1
fi
echo "check_docs: ${#files[@]} files clean (no work-log references, every relative link resolves)"
