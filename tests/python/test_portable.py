"""Portable binaries: the shared library inside each packaged FMU needs no glibc symbol
version newer than 2.17, so the FMU loads on distributions older than the build machine.

The version needs are read from the ELF file itself (the .gnu.version_r section), and
cross-checked with `objdump -T` where binutils is installed."""
from __future__ import annotations

import re
import shutil
import struct
import subprocess
import zipfile

import pytest

from touchdown.paths import FMU_DIR

GLIBC_FLOOR = (2, 17)
UNITS = [("RotorTdb", FMU_DIR / "RotorTdb.fmu"), ("OrbitIdentifier", FMU_DIR / "OrbitIdentifier.fmu")]

SHT_GNU_VERNEED = 0x6FFFFFFE


def version_needs(elf: bytes) -> dict[str, set[str]]:
    """{library: {version, ...}} from the ELF64 little-endian version-needs section."""
    assert elf[:4] == b"\x7fELF" and elf[4] == 2 and elf[5] == 1, "not an ELF64 little-endian file"
    (shoff,) = struct.unpack_from("<Q", elf, 0x28)
    shentsize, shnum = struct.unpack_from("<HH", elf, 0x3A)
    sections = []
    for i in range(shnum):
        _name, sh_type, _flags, _addr, offset, size, link, info = struct.unpack_from(
            "<IIQQQQII", elf, shoff + i * shentsize
        )
        sections.append((sh_type, offset, size, link, info))
    needs: dict[str, set[str]] = {}
    for sh_type, offset, _size, link, count in sections:
        if sh_type != SHT_GNU_VERNEED:
            continue
        strtab = sections[link][1]

        def string(at: int) -> str:
            end = elf.index(b"\0", strtab + at)
            return elf[strtab + at : end].decode()

        entry = offset
        for _ in range(count):
            _version, cnt, file, aux, nxt = struct.unpack_from("<HHIII", elf, entry)
            versions = needs.setdefault(string(file), set())
            a = entry + aux
            for _ in range(cnt):
                _hash, _flags, _other, name, anext = struct.unpack_from("<IHHII", elf, a)
                versions.add(string(name))
                a += anext
            entry += nxt
    return needs


def glibc_versions(names) -> list[tuple[int, ...]]:
    out = []
    for n in names:
        m = re.fullmatch(r"GLIBC_(\d+(?:\.\d+)*)", n)
        if m:
            out.append(tuple(int(p) for p in m.group(1).split(".")))
    return sorted(out)


def packaged_library(fmu, ident, tmp_path):
    with zipfile.ZipFile(fmu) as z:
        data = z.read(f"binaries/linux64/{ident}.so")
    path = tmp_path / f"{ident}.so"
    path.write_bytes(data)
    return data, path


@pytest.mark.parametrize("ident,fmu", UNITS, ids=[u[0] for u in UNITS])
def test_packaged_library_needs_glibc_2_17_at_most(ident, fmu, tmp_path):
    data, path = packaged_library(fmu, ident, tmp_path)
    needs = version_needs(data)
    versions = glibc_versions(v for vs in needs.values() for v in vs)
    assert versions, f"no GLIBC_ version needs found in {ident}.so: {needs}"
    highest = versions[-1]
    shown = ".".join(map(str, highest))
    assert highest <= GLIBC_FLOOR, (
        f"{ident}.so needs GLIBC_{shown} (> 2.17): it will not load on older distributions; "
        f"build with scripts/build-fmus (cargo-zigbuild, target x86_64-unknown-linux-gnu.2.17). "
        f"Needs: {sorted(needs.items())}"
    )
    print(f"{ident}.so: highest glibc symbol version needed GLIBC_{shown}")
    # Only the C runtime: nothing else that an older system may lack.
    allowed = re.compile(r"lib(c|m|dl|pthread|rt|gcc_s|util)\.so\.\d+|ld-linux-x86-64\.so\.2")
    assert all(allowed.fullmatch(lib) for lib in needs), sorted(needs)


@pytest.mark.skipif(shutil.which("objdump") is None, reason="objdump (binutils) not installed")
@pytest.mark.parametrize("ident,fmu", UNITS, ids=[u[0] for u in UNITS])
def test_objdump_agrees(ident, fmu, tmp_path):
    data, path = packaged_library(fmu, ident, tmp_path)
    text = subprocess.run(["objdump", "-T", str(path)], capture_output=True, text=True, check=True).stdout
    from_objdump = glibc_versions(set(re.findall(r"\b(GLIBC_[\d.]+)\b", text)))
    needs = version_needs(data)
    ours = glibc_versions(v for vs in needs.values() for v in vs)
    assert from_objdump[-1] == ours[-1]
