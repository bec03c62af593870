# Function lengths of C++ files, for tools/check/function_lengths.
# Prints one line per function: LINES <tab> FILE:LINE <tab> NAME, where LINES
# counts from the signature's first line to the closing brace, both included.
#
# A brace-matching scanner, not a parser. It skips // and /* */ comments,
# string, character and raw string literals, digit separators (1'000) and
# preprocessor lines. An opening brace at namespace or class level starts:
#   - a namespace (or extern "C") block: scanned on;
#   - a function, when the text since the last ';', '{' or '}' ends in ')'
#     (after qualifiers such as const, noexcept, override, a trailing return
#     type), or is a constructor's initializer list (a brace after ')' or '}');
#   - a class, struct or union: scanned on, members named Class::Member;
#   - anything else (enum, initializer, default member value): skipped whole.
# Everything inside a function is the function's, lambdas and local classes
# included. Unbalanced braces (e.g. across #if branches) end the run with an
# error on stderr and exit status 2.

function reset_file() {
  depth = 0; fdepth = 0; odepth = 0
  in_comment = 0; in_raw = 0; pp_cont = 0
  reset_stmt()
}

function reset_stmt() { stmt = ""; stmt_line = 0 }

function add(s) {
  if (fdepth || odepth) return
  if (stmt_line == 0 && s !~ /^[ \t]*$/) stmt_line = FNR
  stmt = stmt s
}

function trim(s) { sub(/^[ \t]+/, "", s); sub(/[ \t]+$/, "", s); return s }

# s without its trailing qualifiers and trailing return type; "" if s does not
# end as a function's declarator does.
function declarator(s,   prev, i, c, d) {
  s = trim(s)
  # A trailing return type: cut at the last "->" after a ')'.
  if (match(s, /\)[^()]*->/)) {
    i = length(s)
    while (i > 1 && substr(s, i - 1, 2) != "->") i--
    s = trim(substr(s, 1, i - 2))
  }
  do {
    prev = s
    sub(/[ \t]*(const|noexcept|override|final|volatile|mutable|try|&&|&)$/, "", s)
    if (s ~ /noexcept[ \t]*\([^()]*\)$/) sub(/noexcept[ \t]*\([^()]*\)$/, "", s)
    s = trim(s)
  } while (s != prev)
  if (s !~ /\)$/) return ""
  return s
}

# Position of a constructor's initializer list colon (a ':' after ')' that is
# not '::'), 0 if none.
function init_list_colon(s,   i, n, c, j) {
  n = length(s)
  for (i = 1; i <= n; i++) {
    if (substr(s, i, 1) != ":") continue
    if (substr(s, i + 1, 1) == ":" ) { i++; continue }
    if (i > 1 && substr(s, i - 1, 1) == ":") continue
    j = i - 1
    while (j > 0 && substr(s, j, 1) ~ /[ \t]/) j--
    if (j > 0 && substr(s, j, 1) == ")") return i
  }
  return 0
}

# The function's name: the token before the parameter list's '('.
function func_name(s,   i, d, c, name, eq) {
  i = length(s); d = 0
  for (; i > 0; i--) {
    c = substr(s, i, 1)
    if (c == ")") d++
    else if (c == "(") { d--; if (d == 0) break }
  }
  name = trim(substr(s, 1, i - 1))
  if (name ~ /\]$/) {  # a lambda: name it after the variable it initialises
    eq = index(name, "=")
    if (eq) name = trim(substr(name, 1, eq - 1))
    else { sub(/\([^(]*$/, "", name); name = trim(name) }  # the object it is passed to
    sub(/.*[ \t*&]/, "", name)
    return "lambda " name
  }
  if (match(name, /operator[ \t]*[^A-Za-z0-9_ \t].*$/)) return substr(name, RSTART)
  sub(/.*[ \t*&]/, "", name)
  return name
}

function class_name(s,   name, colon) {
  if ((colon = single_colon(s)) > 0) s = substr(s, 1, colon - 1)  # not the bases
  name = ""
  while (match(s, /(^|[^A-Za-z0-9_])(class|struct|union)[ \t]+[A-Za-z_][A-Za-z0-9_]*/)) {
    name = substr(s, RSTART, RLENGTH)
    s = substr(s, RSTART + RLENGTH)
  }
  sub(/.*[ \t]/, "", name)
  return name
}

# Position of the first ':' that is not part of '::', 0 if none.
function single_colon(s,   i, n) {
  n = length(s)
  for (i = 1; i <= n; i++) {
    if (substr(s, i, 1) != ":") continue
    if (substr(s, i + 1, 1) == ":") { i++; continue }
    return i
  }
  return 0
}

# s without a leading "template <...>" (whose default arguments hold '=').
function strip_template(s,   i, n, c, d) {
  if (s !~ /^[ \t]*template[ \t]*</) return s
  n = length(s); d = 0
  for (i = index(s, "<"); i <= n; i++) {
    c = substr(s, i, 1)
    if (c == "<") d++
    else if (c == ">" && --d == 0) return substr(s, i + 1)
  }
  return s
}

function scope_prefix(   d, p) {
  p = ""
  for (d = 1; d <= depth; d++) if (kind[d] == "C" && cname[d] != "") p = p cname[d] "::"
  return p
}

function open_brace(   s, k, d, colon, last) {
  if (fdepth || odepth) { depth++; kind[depth] = "B"; return }
  s = strip_template(stmt)
  k = "O"
  last = trim(s); last = substr(last, length(last), 1)
  if (last == "(" || last == "," || last == "=") k = "O"  # a braced argument or initializer
  else if (s ~ /(^|[^A-Za-z0-9_])namespace([^A-Za-z0-9_]|$)/ || s ~ /^[ \t]*extern[ \t]*""[ \t]*$/) k = "N"
  else if ((colon = init_list_colon(s)) > 0) {
    k = (last == ")" || last == "}") ? "F" : "I"
  } else if (declarator(s) != "") k = "F"
  else if (s ~ /(^|[^A-Za-z0-9_=!<>])=([^=]|$)/) k = "O"
  else if (s ~ /(^|[^A-Za-z0-9_])enum([^A-Za-z0-9_]|$)/) k = "O"
  else if (s ~ /(^|[^A-Za-z0-9_])(class|struct|union)([^A-Za-z0-9_]|$)/) k = "C"
  depth++; kind[depth] = k
  if (k == "F") {
    if (colon) s = substr(s, 1, colon - 1)
    fdepth = depth; fstart = stmt_line ? stmt_line : FNR
    fname = scope_prefix() func_name(declarator(s))
    sub(/^::/, "", fname)
  } else if (k == "C") {
    cname[depth] = class_name(s)
  }
  if (k == "O" || k == "I") odepth = depth
  if (k != "I") reset_stmt()
}

function close_brace(   k) {
  if (depth == 0) { unbalanced = unbalanced FILENAME ":" FNR ": '}' without '{'\n"; return }
  k = kind[depth]
  if (depth == fdepth) {
    printf "%d\t%s:%d\t%s\n", FNR - fstart + 1, FILENAME, fstart, fname
    fdepth = 0
  }
  if (depth == odepth) odepth = 0
  depth--
  if (k == "I") add("{}")
  else if (!fdepth && !odepth) reset_stmt()
}

function end_file() {
  if (depth != 0 || in_comment || in_raw)
    unbalanced = unbalanced FILENAME ": unbalanced braces or unterminated comment at end of file\n"
}

FNR == 1 { if (NR > 1) end_file(); reset_file() }

{
  line = $0; n = length(line); i = 1
  if (!in_comment && !in_raw) {
    if (pp_cont) { pp_cont = (line ~ /\\$/); next }
    if (line ~ /^[ \t]*#/) { pp_cont = (line ~ /\\$/); next }
  }
  while (i <= n) {
    if (in_comment) {
      j = index(substr(line, i), "*/")
      if (j == 0) { i = n + 1; break }
      in_comment = 0; i += j + 1; continue
    }
    if (in_raw) {
      j = index(substr(line, i), raw_end)
      if (j == 0) { i = n + 1; break }
      in_raw = 0; i += j - 1 + length(raw_end); add("\"\""); continue
    }
    c = substr(line, i, 1)
    if (c == "/") {
      c2 = substr(line, i + 1, 1)
      if (c2 == "/") break
      if (c2 == "*") { in_comment = 1; i += 2; continue }
    }
    if (c == "\"") {
      p = substr(line, 1, i - 1)
      if (p ~ /(^|[^A-Za-z0-9_])(u8|u|U|L)?R$/) {  # raw string R"delim( ... )delim"
        j = index(substr(line, i + 1), "(")
        raw_end = ")" substr(line, i + 1, j - 1) "\""
        in_raw = 1; i += j + 1; continue
      }
      for (j = i + 1; j <= n; j++) {
        c2 = substr(line, j, 1)
        if (c2 == "\\") j++
        else if (c2 == "\"") break
      }
      add("\"\""); i = j + 1; continue
    }
    if (c == "'") {
      p = substr(line, 1, i - 1)
      # A digit separator (1'000), unless the letters before are a prefix (u8'a').
      if (p ~ /[A-Za-z0-9_]$/ && p !~ /(^|[^A-Za-z0-9_])(u8|u|U|L)$/) { i++; continue }
      for (j = i + 1; j <= n; j++) {
        c2 = substr(line, j, 1)
        if (c2 == "\\") j++
        else if (c2 == "'") break
      }
      add("''"); i = j + 1; continue
    }
    if (c == "{") open_brace()
    else if (c == "}") close_brace()
    else if (c == ";") { if (!fdepth && !odepth) reset_stmt() }
    else if (c == ":" && !fdepth && !odepth && stmt ~ /^[ \t]*(public|private|protected)[ \t]*$/) reset_stmt()
    else add(c)
    i++
  }
  add(" ")
}

END {
  if (NR > 0) end_file()
  if (unbalanced != "") { printf "%s", unbalanced > "/dev/stderr"; exit 2 }
}
