"""A stand-alone IGES 5.3 structure checker (standard library only) for the tests.

It re-reads a file from its text, independently of the writer, and checks what CAD kernels
forgive but other readers do not (IGES 5.3, section 2): 80-column lines, section letters in
the order S G D P T, sequence numbers 1.. per section, two directory lines per entity that
agree on the type, the P pointer and line count of each entity, the DE back-pointers of
every parameter line, the terminate counts, the Global section (delimiters, units flag and
name, resolution, version flag), and the parameter counts of entities 126, 128 and 406.
``check(path)`` returns the parsed file or raises :class:`IgesStructureError`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

UNIT_NAMES = {1: "IN", 2: "MM", 4: "FT", 5: "MI", 6: "M", 7: "KM", 8: "MIL", 9: "UM",
              10: "CM", 11: "UIN"}


class IgesStructureError(AssertionError):
    """The file breaks a structural rule of IGES 5.3."""


@dataclass
class Entity:
    de: int
    type: int
    form: int
    status: str
    label: str
    params: list = field(default_factory=list)
    property_pointers: list = field(default_factory=list)


@dataclass
class IgesFile:
    start: str
    glob: list
    entities: dict  # DE pointer -> Entity
    counts: dict

    @property
    def units_flag(self) -> int:
        return int(self.glob[13])

    @property
    def units_name(self) -> str:
        return self.glob[14]

    @property
    def resolution(self) -> float:
        return float(self.glob[18])

    @property
    def version(self) -> int:
        return int(self.glob[22])

    def names(self) -> dict:
        """DE of each 126/128 -> the name of its 406-15 property (or its label)."""
        out = {}
        for e in self.entities.values():
            if e.type in (126, 128):
                nm = e.label
                for p in e.property_pointers:
                    q = self.entities[p]
                    if q.type == 406 and q.form == 15:
                        nm = q.params[2]
                out[e.de] = nm
        return out


def _fail(msg: str):
    raise IgesStructureError(msg)


def _tokens(text: str, pdelim: str, rdelim: str) -> list:
    """Split free-format parameter text into values (Hollerith strings decoded, empty
    parameters as None); stops at the record delimiter."""
    out = []
    i, n = 0, len(text)
    while i < n:
        j = i
        while j < n and text[j] == " ":
            j += 1
        k = j
        while k < n and text[k].isdigit():
            k += 1
        if k < n and k > j and text[k] == "H":
            m = int(text[j:k])
            s = text[k + 1:k + 1 + m]
            if len(s) != m:
                _fail(f"Hollerith string {text[j:k + 1 + m]!r} shorter than {m}")
            out.append(s)
            i = k + 1 + m
            if i < n and text[i] not in (pdelim, rdelim):
                _fail(f"no delimiter after Hollerith string {s!r}")
        else:
            k = j
            while k < n and text[k] not in (pdelim, rdelim):
                k += 1
            tok = text[j:k].strip()
            out.append(tok if tok else None)
            i = k
        if i >= n:
            _fail("record without terminator")
        if text[i] == rdelim:
            return out
        i += 1
    _fail("record without terminator")


def _real(s) -> float:
    return float(str(s).replace("D", "E").replace("d", "e"))


def check(path) -> IgesFile:
    raw = Path(path).read_bytes()
    try:
        text = raw.decode("ascii")
    except UnicodeDecodeError:
        _fail("file is not ASCII")
    lines = text.splitlines()
    sections: dict = {k: [] for k in "SGDPT"}
    order = []
    for n, line in enumerate(lines, start=1):
        if len(line) != 80:
            _fail(f"line {n} has {len(line)} columns, expected 80")
        letter, seq = line[72], line[73:80]
        if letter not in sections:
            _fail(f"line {n}: section letter {letter!r} in column 73")
        if not order or order[-1] != letter:
            if letter in order:
                _fail(f"line {n}: section {letter} appears twice")
            order.append(letter)
        sec = sections[letter]
        if not seq.strip().isdigit() or int(seq) != len(sec) + 1 or seq != f"{int(seq):>7}":
            _fail(f"line {n}: sequence {seq!r} in section {letter}, expected {len(sec) + 1}")
        sec.append(line[:72])
    if "".join(order) != "SGDPT":
        _fail(f"sections in order {''.join(order)}, expected SGDPT")

    # terminate
    t = sections["T"]
    if len(t) != 1:
        _fail(f"{len(t)} terminate lines")
    counts = {}
    for i, k in enumerate("SGDP"):
        f = t[0][8 * i:8 * i + 8]
        if f[0] != k or not f[1:].strip().isdigit():
            _fail(f"terminate field {f!r}, expected {k} and a count")
        counts[k] = int(f[1:])
        if counts[k] != len(sections[k]):
            _fail(f"terminate says {counts[k]} {k} lines, file has {len(sections[k])}")
    if t[0][32:].strip():
        _fail("terminate line not blank after column 32")

    # global
    g = "".join(sections["G"])
    pdelim, rdelim = ",", ";"
    if g.startswith("1H"):
        pdelim = g[2]
    glob = _tokens(g, pdelim, rdelim)
    if len(glob) < 25:
        _fail(f"Global section has {len(glob)} parameters, expected at least 25")
    flag = int(glob[13])
    if flag not in UNIT_NAMES and flag != 3:
        _fail(f"units flag {flag}")
    if flag != 3 and glob[14].upper() != UNIT_NAMES[flag]:
        _fail(f"units flag {flag} with units name {glob[14]!r}, expected {UNIT_NAMES[flag]!r}")
    if not _real(glob[18]) > 0:
        _fail(f"minimum resolution {glob[18]!r} must be positive")
    if int(glob[22]) != 11:
        _fail(f"version flag {glob[22]}, expected 11 (IGES 5.3)")

    # directory
    d = sections["D"]
    if len(d) % 2:
        _fail(f"odd number ({len(d)}) of directory lines")
    entities = {}
    pinfo = {}
    for i in range(0, len(d), 2):
        a = [d[i][8 * k:8 * k + 8] for k in range(9)]
        b = [d[i + 1][8 * k:8 * k + 8] for k in range(9)]
        de = i + 1
        if int(a[0]) != int(b[0]):
            _fail(f"DE {de}: entity type {a[0].strip()} / {b[0].strip()} on its two lines")
        status = a[8].strip()
        if len(status) != 8 or not status.isdigit():
            _fail(f"DE {de}: status {a[8]!r}, expected 8 digits")
        entities[de] = Entity(de, int(a[0]), int(b[4]), status, b[7].strip())
        pinfo[de] = (int(a[1]), int(b[3]))

    # parameter data
    p = sections["P"]
    owner = []
    for n, line in enumerate(p, start=1):
        if line[64] != " ":
            _fail(f"P line {n}: column 65 is {line[64]!r}, expected blank")
        field_ = line[65:72]
        if not field_.strip().isdigit() or field_ != f"{int(field_):>7}":
            _fail(f"P line {n}: DE pointer field {field_!r}")
        owner.append(int(field_))
    covered = 0
    for de, (start, count) in pinfo.items():
        if start < 1 or start + count - 1 > len(p):
            _fail(f"DE {de}: P lines {start}..{start + count - 1} outside the P section")
        rows = range(start - 1, start - 1 + count)
        for r in rows:
            if owner[r] != de:
                _fail(f"P line {r + 1} points back to DE {owner[r]}, expected {de}")
        covered += count
        body = "".join(p[r][:64] for r in rows)
        if not p[start - 2 + count][:64].rstrip().endswith(rdelim):
            _fail(f"DE {de}: last P line does not end the record with {rdelim!r}")
        vals = _tokens(body, pdelim, rdelim)
        e = entities[de]
        if int(vals[0]) != e.type:
            _fail(f"DE {de}: P data starts with type {vals[0]}, directory says {e.type}")
        e.params = vals
    if covered != len(p):
        _fail(f"{len(p) - covered} P lines belong to no entity")

    for e in entities.values():
        _check_entity(e, entities)
    return IgesFile(" ".join(sections["S"]).strip(), glob, entities, counts)


def _trailing(e: Entity, used: int, entities: dict):
    """Optional associativity and property pointer groups after ``used`` parameters."""
    rest = e.params[used:]
    if not rest:
        return
    na = int(rest[0])
    if len(rest) < 1 + na:
        _fail(f"DE {e.de}: {na} associativities announced, {len(rest) - 1} given")
    rest = rest[1 + na:]
    if rest:
        npr = int(rest[0])
        if len(rest) != 1 + npr:
            _fail(f"DE {e.de}: {npr} properties announced, {len(rest) - 1} given")
        e.property_pointers = [int(x) for x in rest[1:]]
        for q in e.property_pointers:
            if q not in entities:
                _fail(f"DE {e.de}: property pointer {q} is no directory entry")


def _check_entity(e: Entity, entities: dict):
    v = e.params
    if e.type == 126:
        K, M = int(v[1]), int(v[2])
        N = 1 + K - M
        A = N + 2 * M
        used = 1 + 16 + A + 4 * K  # type + indices 1..16+A+4K
        if len(v) < used:
            _fail(f"DE {e.de}: entity 126 with K={K}, M={M} needs {used} parameters, "
                  f"has {len(v)}")
        knots = [_real(x) for x in v[7:8 + A]]
        if any(b < a for a, b in zip(knots, knots[1:])):
            _fail(f"DE {e.de}: decreasing knots")
        if any(_real(x) <= 0 for x in v[8 + A:9 + A + K]):
            _fail(f"DE {e.de}: non-positive weight")
        _trailing(e, used, entities)
    elif e.type == 128:
        K1, K2, M1, M2 = (int(x) for x in v[1:5])
        A = 1 + K1 + M1  # N1 + 2 M1
        B = 1 + K2 + M2
        C = (1 + K1) * (1 + K2)
        used = 1 + 15 + A + B + 4 * C
        if len(v) < used:
            _fail(f"DE {e.de}: entity 128 needs {used} parameters, has {len(v)}")
        _trailing(e, used, entities)
    elif e.type == 406:
        if e.form == 15 and (int(v[1]) != 1 or len(v) < 3):
            _fail(f"DE {e.de}: name property with {v[1]} values")
