"""The hostile-input corpus: a few hundred bad inputs across every file kind and command of `mien`.

Each case is one command line of the real `mien` with the bad file (or flag) it is given, and what
its one-line rejection must name (the file, and the field or option where the input says which).
Next to the bad inputs of each kind is a control: the same command on a good file, which must exit
0, so that a rejection is the reader's and not a command that cannot run at all.

The classes are those of docs/fuzzing.md's sweep: deep nesting, huge counts in headers, truncation,
NaN and infinities, duplicate keys, out-of-range values, wrong types, binary garbage, files that end
early, text that is not UTF-8, huge lines; and for flags: empty, NaN, inf, negative, huge, wrong
type, missing file, a directory instead of a file, an output path that cannot be written, a flag
given twice. Every input is made here from the repository's own files (config/, tests/data/);
nothing is read from the shared data.
"""

from __future__ import annotations

import dataclasses
import json
import os
import random
import re
import struct
from pathlib import Path


@dataclasses.dataclass
class Case:
    kind: str  # the file kind or command it attacks ("yaml:behaviour", "obj", "flags:render" ...)
    name: str  # what is wrong, for the report
    args: list[str]  # after `mien`
    names: list[str]  # what the error line must contain (the file, the field, the option)
    env: dict[str, str] = dataclasses.field(default_factory=dict)
    expect_ok: bool = False  # a control: must exit 0
    known: str = ""  # a finding seen and not fixed yet: reported apart, does not fail the sweep
    timeout: float = 20.0


ARKIT_NAMES: list[str] = []


def _arkit_names(repo: Path) -> list[str]:
    text = (repo / "face/arkit.h").read_text()
    block = text[text.index("kArkitBlendshapeNames = {") :]
    block = block[: block.index("};")]
    return re.findall(r'"(\w+)"', block)


class Corpus:
    def __init__(self, repo: Path, work: Path, dumps: dict[str, str]):
        self.repo = repo
        self.dir = work / "corpus"
        self.out = work / "out"
        self.dir.mkdir(parents=True, exist_ok=True)
        self.out.mkdir(parents=True, exist_ok=True)
        self.cases: list[Case] = []
        self.dumps = dumps
        self.rng = random.Random(16)
        self.data = repo / "tests/data"

    # --- helpers -------------------------------------------------------------------------------
    def write(self, name: str, content: bytes | str) -> str:
        path = self.dir / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(content.encode() if isinstance(content, str) else content)
        return str(path)

    def o(self, name: str) -> str:
        return str(self.out / name)

    def add(self, kind: str, name: str, args: list[str], names: list[str], **kw) -> None:
        self.cases.append(Case(kind, name, args, names, **kw))

    def bad_file(self, kind: str, name: str, filename: str, content: bytes | str, command, extra_names=(), **kw):
        """A bad file given to `command(path)`; the error must name the file and `extra_names`."""
        path = self.write(filename, content)
        self.add(kind, name, command(path), [path, *extra_names], **kw)

    def garbage(self, size: int) -> bytes:
        return bytes(self.rng.randrange(256) for _ in range(size))

    # --- YAML configs --------------------------------------------------------------------------
    def yaml_kind(self, kind: str, base: str, command, label: str | None = None) -> None:
        """The YAML classes against one config kind, read by `command(path)`."""
        label = label or kind
        k = f"yaml:{label}"
        tag = label.replace("/", "_")
        lines = base.splitlines()
        top = [i for i, line in enumerate(lines) if re.match(r"^[A-Za-z_][\w]*:", line)]
        first_key = lines[top[0]].split(":")[0]
        control = self.write(f"yaml/{tag}/control.yaml", base)
        self.add(k, "control (the good file)", command(control), [], expect_ok=True)
        bf = lambda name, fn, text, *extra: self.bad_file(k, name, f"yaml/{tag}/{fn}", text, command, extra)
        bf("flow that ends early", "truncated-flow.yaml", base[: len(base) // 2] + "\nzz: [1, 2")
        bf("quoted string that ends early", "truncated-quote.yaml", base + '\nzz: "unterminated\n')
        bf("file cut mid-line", "cut.yaml", base[: len(base) * 2 // 3].rstrip("\n") + "\n  - {a: [")
        bf("unknown key", "unknown-key.yaml", base + "\nzz_unknown_key: 1\n", "zz_unknown_key")
        end = top[1] if len(top) > 1 else len(lines)
        block = "\n".join(lines[top[0] : end])
        bf("duplicate top-level key", "duplicate-key.yaml", base + "\n" + block + "\n", first_key)
        bf("second YAML document", "two-documents.yaml", base + "\n---\n" + block + "\n")
        bf("deep flow nesting (100,000)", "deep-flow.yaml", f"{first_key}: " + "[" * 100000 + "]" * 100000 + "\n")
        bf("deep mapping nesting (100,000)", "deep-map.yaml", f"{first_key}: " + "{a: " * 100000 + "1" + "}" * 100000)
        bf(
            "deep block nesting (3,000)",
            "deep-block.yaml",
            f"{first_key}:\n" + "".join(" " * (i + 1) + f"k{i}:\n" for i in range(3000)),
        )
        bomb = "a0: &a0 [x, x, x, x, x, x, x, x, x]\n"
        for level in range(1, 9):
            bomb += f"a{level}: &a{level} [" + ", ".join([f"*a{level - 1}"] * 9) + "]\n"
        bf("alias bomb (9^9 leaves)", "alias-bomb.yaml", bomb + f"{first_key}: *a8\n")
        bf("self alias", "self-alias.yaml", f"{first_key}: &s [*s]\n")
        bf("huge line (a 4 MB key)", "huge-line.yaml", base + "\n" + "x" * (4 << 20) + ": 1\n")
        bf("not UTF-8", "not-utf8.yaml", base.encode() + b"\nzz\xff\xfe: \xc3\x28\n")
        bf("binary garbage", "garbage.yaml", self.garbage(3000))
        bf("NUL bytes", "nul.yaml", base.encode()[:200] + b"\x00" * 64 + base.encode()[200:])
        bf("tab indentation", "tabs.yaml", f"{first_key}:\n\tx: 1\n")
        bf("top level a sequence", "sequence.yaml", "- 1\n- 2\n")
        bf("top level a scalar", "scalar.yaml", "42\n")
        # Numbers: the first few numeric values each replaced, one file per replacement.
        numbers = [m for m in re.finditer(r"(?<=[:\[, ] )-?\d+(?:\.\d+)?(?=\s*[,}\]\n#]|$)", base, re.M)]
        numbers = [m for m in numbers if "#" not in base[base.rfind("\n", 0, m.start()) + 1 : m.start()]]
        seen = 0
        for m in numbers:
            if seen == 2:
                break
            # the field the number belongs to: the key before it on its line
            line_start = base.rfind("\n", 0, m.start()) + 1
            key = re.findall(r"([\w.]+):", base[line_start : m.start()])
            if not key:
                continue
            seen += 1
            for bad, what in ((".nan", "nan"), (".inf", "inf"), ("-.inf", "-inf"), ("1e999", "1e999"),
                              ("[1]", "sequence"), ("abc", "text")):
                text = base[: m.start()] + bad + base[m.end() :]
                bf(f"{key[-1]} {what}", f"number{seen}-{what}.yaml", text, key[-1])
        self.add(k, "missing file", command(str(self.dir / f"yaml/{tag}/missing.yaml")),
                 [str(self.dir / f"yaml/{tag}/missing.yaml")])
        folder = self.dir / f"yaml/{tag}/a-folder.yaml"
        folder.mkdir(exist_ok=True)
        self.add(k, "a folder", command(str(folder)), [str(folder)])
        bf("empty file", "empty.yaml", "") if kind not in OPTIONAL_KINDS else None

    # --- .fap ----------------------------------------------------------------------------------
    def fap(self) -> None:
        example = (self.data / "fap/example.fap").read_text()
        readers = {
            "fap info": lambda p: ["fap", "info", p],
            "fap encode": lambda p: ["fap", "encode", p, "-o", self.o("x.stream")],
            "face pose": lambda p: ["face", "pose", "procedural", "--fap-file", p],
            "behave --speech": lambda p: ["behave", "--seconds", "0.2", "-o", self.o("b.fap"), "--speech", p],
            "speech train-pca": lambda p: ["speech", "train-pca", p, "-o", self.o("pca.json")],
            "fap export-gltf": lambda p: ["fap", "export-gltf", p, "-o", self.o("x.glb"), "--model", "procedural"],
        }
        header, rest = example.split("2.1 mien-example 25 10\n")[0], example.split("2.1 mien-example 25 10\n")[1]
        mask = "1 " * 68
        frame = "0 " + " ".join(["100"] * 68)
        bad = {
            "header claims 10,000,000 frames": (f"2.1 x 25 10000000\n{mask}\n{frame}\n", "frames"),
            "header claims 2^64 frames": (f"2.1 x 25 18446744073709551616\n", "18446744073709551616"),
            "header claims -1 frames": ("2.1 x 25 -1\n", "-1"),
            "fps 0": ("2.1 x 0 1\n" + mask + "\n" + frame + "\n", "fps"),
            "fps nan": ("2.1 x nan 1\n" + mask + "\n" + frame + "\n", "nan"),
            "fps inf": ("2.1 x inf 1\n" + mask + "\n" + frame + "\n", "inf"),
            "fps 1e999": ("2.1 x 1e999 1\n" + mask + "\n" + frame + "\n", "1e999"),
            "version 9.9": ("9.9 x 25 1\n" + mask + "\n" + frame + "\n", "9.9"),
            "mask of 3 bits": ("2.1 x 25 1\n1 1 1\n0 1 2 3\n", "mask"),
            "mask bit 7": ("2.1 x 25 1\n" + "7 " * 68 + "\n" + frame + "\n", "7"),
            "value nan": ("2.1 x 25 1\n" + mask + "\n0 nan" + " 1" * 67 + "\n", "nan"),
            "value inf": ("2.1 x 25 1\n" + mask + "\n0 inf" + " 1" * 67 + "\n", "inf"),
            "value 1e999": ("2.1 x 25 1\n" + mask + "\n0 1e999" + " 1" * 67 + "\n", "1e999"),
            "value huge integer": ("2.1 x 25 1\n" + mask + "\n0 99999999999999999999" + " 1" * 67 + "\n", "99999999999999999999"),
            "value text": ("2.1 x 25 1\n" + mask + "\n0 abc" + " 1" * 67 + "\n", "abc"),
            "too few values": ("2.1 x 25 1\n" + mask + "\n0 1 2 3\n", ""),
            "frame number text": ("2.1 x 25 1\n" + mask + "\nx" + " 1" * 68 + "\n", ""),
            "header only": ("2.1 x 25 1\n", ""),
            "empty file": ("", ""),
            "binary garbage": (self.garbage(2000), ""),
            "not UTF-8 name": (b"2.1 \xff\xfe 25 1\n" + mask.encode() + b"\n" + frame.encode() + b"\n", ""),
            "huge line (4 MB)": ("2.1 x 25 1\n" + mask + "\n0" + " 1" * (2 << 20) + "\n", ""),
            "NUL in values": (("2.1 x 25 1\n" + mask + "\n").encode() + b"0 1\x00 2" + b" 1" * 66 + b"\n", ""),
        }
        for reader, command in readers.items():
            k = f"fap:{reader}"
            self.add(k, "control (tests/data/fap/example.fap)", command(str(self.data / "fap/example.fap")), [],
                     expect_ok=True)
            for name, (text, field) in bad.items():
                if reader != "fap info" and name not in (
                    "header claims 10,000,000 frames", "fps nan", "value nan", "value inf", "binary garbage",
                    "huge line (4 MB)", "empty file", "mask of 3 bits"):
                    continue
                slug = re.sub(r"\W+", "-", name)
                self.bad_file(k, name, f"fap/{reader.replace(' ', '_')}/{slug}.fap", text, command,
                              [field] if field else [])
            self.add(k, "missing file", command(str(self.dir / "fap/missing.fap")), [str(self.dir / "fap/missing.fap")])
            (self.dir / "fap/folder.fap").mkdir(parents=True, exist_ok=True)
            self.add(k, "a folder", command(str(self.dir / "fap/folder.fap")), [str(self.dir / "fap/folder.fap")])

    # --- the compact FAP stream -----------------------------------------------------------------
    def fap_stream(self) -> None:
        k = "fap-stream"
        command = lambda p: ["fap", "decode", p, "-o", self.o("d.fap")]
        good = self.out / "control.stream"
        self.add(k, "control (encode example.fap)", ["fap", "encode", str(self.data / "fap/example.fap"), "-o",
                                                      str(good)], [], expect_ok=True)
        bad = {
            "packet length 2^32-1": struct.pack("<I", 0xFFFFFFFF) + b"MFS",
            "packet length past the file": struct.pack("<I", 1000) + b"\xff\x4d\x46\x53",
            "garbage packet": struct.pack("<I", 7) + b"garbage",
            "file ends inside the length": b"\x05\x00",
            "zero-length packets": b"\x00\x00\x00\x00" * 1000,
            "binary garbage": self.garbage(4000),
            "empty file": b"",
        }
        for name, content in bad.items():
            self.bad_file(k, name, f"stream/{re.sub(r'[^a-z0-9]+', '-', name)}.stream", content, command)

    # --- meshes --------------------------------------------------------------------------------
    def obj(self) -> None:
        k = "obj"
        command = lambda p: ["face", "info", p]
        self.add(k, "control (tests/data/face/tiny.obj)", command(str(self.data / "face/tiny.obj")), [], expect_ok=True)
        tri = "o skin\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"
        bad = {
            "vertex nan": ("o skin\nv 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "nan"),
            "vertex inf": ("o skin\nv inf 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "inf"),
            "vertex -inf": ("o skin\nv -inf 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "inf"),
            "vertex 1e39": ("o skin\nv 1e39 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "1e39"),
            "vertex 1e999": ("o skin\nv 1e999 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "1e999"),
            "vertex two coordinates": ("o skin\nv 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", ""),
            "vertex text": ("o skin\nv a b c\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", ""),
            "face index past the vertices": (tri + "f 1 2 7\n", "7"),
            "face index 0": (tri + "f 0 1 2\n", "0"),
            "face index -9": (tri + "f -9 1 2\n", "-9"),
            "face index 2^64": (tri + "f 1 2 18446744073709551617\n", "18446744073709551617"),
            "face index 2^31": (tri + "f 1 2 2147483648\n", "2147483648"),
            "face of two corners": (tri + "f 1 2\n", ""),
            "vertex colour nan": ("o skin\nv 0 0 0 nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "nan"),
            "vertex 10^4000000 (a 4 MB number)": ("o skin\nv 1" + "0" * (4 << 20) + " 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", ""),
            "no faces": (tri, ""),
            "empty file": ("", ""),
            "binary garbage": (self.garbage(3000), ""),
            "not UTF-8 object name": (b"o \xff\xfe\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", ""),
            "ends mid-line": (tri + "f 1 2", ""),
            "NUL bytes": (b"o skin\nv 0 0 \x00\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", ""),
        }
        for name, (text, field) in bad.items():
            self.bad_file(k, name, f"obj/{re.sub(r'[^a-z0-9]+', '-', name)}.obj", text, command, [field] if field else [])
        self.add(k, "missing file", command(str(self.dir / "obj/missing.obj")), [str(self.dir / "obj/missing.obj")])
        (self.dir / "obj/folder.obj").mkdir(parents=True, exist_ok=True)
        self.add(k, "a folder", command(str(self.dir / "obj/folder.obj")), [str(self.dir / "obj/folder.obj")])
        # the posed OBJ of face fit-faps
        head = self.repo / "config/faces/ict_head.obj"
        fit = lambda p: ["face", "fit-faps", str(head), "--pose", p, "-o", self.o("fit.fap")]
        self.add("obj:fit-faps", "control (the shipped head as its own pose)", fit(str(head)), [], expect_ok=True)
        head_text = head.read_text()
        self.bad_file("obj:fit-faps", "pose vertex nan", "obj/pose-nan.obj",
                      re.sub(r"^v [^\n]*", "v nan 0 0", head_text, count=1, flags=re.M), fit, ["nan"])
        self.bad_file("obj:fit-faps", "pose with fewer vertices", "obj/pose-short.obj", tri + "f 1 2 3\n", fit)

    def gltf(self) -> None:
        k = "gltf"
        command = lambda p: ["face", "info", p]
        positions = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)

        def doc(accessor=None, view=None, buffer=None, extra=None, data=positions):
            import base64

            d = {
                "asset": {"version": "2.0"},
                "scene": 0,
                "scenes": [{"nodes": [0]}],
                "nodes": [{"mesh": 0, "name": "skin"}],
                "meshes": [{"name": "skin", "primitives": [{"attributes": {"POSITION": 0}}]}],
                "buffers": [{"byteLength": len(data),
                             "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()}],
                "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": len(data)}],
                "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                               "min": [0, 0, 0], "max": [1, 1, 0]}],
            }
            d["accessors"][0].update(accessor or {})
            d["bufferViews"][0].update(view or {})
            d["buffers"][0].update(buffer or {})
            d.update(extra or {})
            return json.dumps(d)

        self.bad_file(k, "control (a triangle)", "gltf/control.gltf", doc(), command)
        self.cases[-1].expect_ok, self.cases[-1].names = True, []
        bad = {
            "accessor count near 2^64/3": doc({"count": 6148914691236517206}),
            "accessor count one past the view": doc({"count": 4}),
            "accessor byteOffset near 2^64": doc({"byteOffset": 18446744073709551000}),
            "accessor count -1": doc({"count": -1}),
            "accessor count text": doc({"count": "3"}),
            "view byteLength past the buffer": doc(view={"byteLength": 10000}),
            "view byteOffset past the buffer": doc(view={"byteOffset": 1000}),
            "buffer byteLength longer than its data": doc(buffer={"byteLength": 1000}),
            "buffer uri missing file": doc(buffer={"uri": "no-such-file.bin"}),
            "buffer uri /dev/zero": doc(buffer={"uri": "/dev/zero"}),
            "buffer uri a folder": doc(buffer={"uri": "."}),
            "buffer uri bad base64": doc(buffer={"uri": "data:application/octet-stream;base64,!!!!"}),
            "scene 3": doc(extra={"scene": 3}),
            "node mesh 9": doc(extra={"nodes": [{"mesh": 9}]}),
            "node matrix 1e39": doc(extra={"nodes": [{"mesh": 0, "matrix": [1e39, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]}]}),
            "node matrix 1e999": doc(extra={"nodes": [{"mesh": 0}]}).replace('"mesh": 0}', '"mesh": 0, "scale": [1e999, 1, 1]}', 1),
            "node cycle": doc(extra={"nodes": [{"mesh": 0, "children": [1]}, {"children": [0]}]}),
            "node its own child": doc(extra={"nodes": [{"mesh": 0, "children": [0]}]}),
            "positions nan": doc(data=struct.pack("<9f", float("nan"), 0, 0, 1, 0, 0, 0, 1, 0)),
            "positions inf": doc(data=struct.pack("<9f", float("inf"), 0, 0, 1, 0, 0, 0, 1, 0)),
            "indices past the vertices": doc(extra={"meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}]}).replace(
                '"accessors": [', '"accessors": [{"bufferView": 1, "componentType": 5125, "count": 3, "type": "SCALAR"}, ', 0),
            "extras nested 100,000 deep": doc().replace('"asset": {', '"extras": ' + "[" * 100000 + "]" * 100000 + ', "asset": {'),
            "truncated JSON": doc()[:150],
            "duplicate key": doc().replace('"scene": 0', '"scene": 0, "scene": 0'),
            "JSON number 1e999": doc({"min": [1e999, 0, 0]}).replace("Infinity", "1e999"),
            "not UTF-8": doc().replace('"skin"', '"\udcff"').encode("utf-8", "surrogateescape"),
            "binary garbage": self.garbage(3000),
            "empty file": "",
            "top level an array": "[1, 2, 3]",
        }
        for name, text in bad.items():
            self.bad_file(k, name, f"gltf/{re.sub(r'[^a-z0-9]+', '-', name)}.gltf", text, command)
        # GLB: header and chunk counts
        body = json.loads(doc())
        del body["buffers"][0]["uri"]
        js = json.dumps(body).encode()
        js += b" " * (-len(js) % 4)
        binary = positions + b"\0" * (-len(positions) % 4)

        def glb(version=2, length=None, json_length=None, bin_length=None, cut=None):
            chunks = struct.pack("<I", json_length if json_length is not None else len(js)) + b"JSON" + js
            chunks += struct.pack("<I", bin_length if bin_length is not None else len(binary)) + b"BIN\0" + binary
            total = 12 + len(chunks)
            blob = b"glTF" + struct.pack("<II", version, length if length is not None else total) + chunks
            return blob[:cut] if cut else blob

        self.bad_file("glb", "control (a triangle)", "glb/control.glb", glb(), command)
        self.cases[-1].expect_ok, self.cases[-1].names = True, []
        for name, blob in {
            "version 1": glb(version=1),
            "length 2^32-1": glb(length=0xFFFFFFFF),
            "length 0": glb(length=0),
            "JSON chunk length 2^32-1": glb(json_length=0xFFFFFFFF),
            "BIN chunk length 2^32-4": glb(bin_length=0xFFFFFFFC),
            "cut in the JSON chunk": glb(cut=40),
            "cut in the BIN chunk": glb(cut=len(glb()) - 8),
            "header only": b"glTF\x02\0\0\0\x0c\0\0\0",
            "garbage after the magic": b"glTF" + self.garbage(500),
        }.items():
            self.bad_file("glb", name, f"glb/{re.sub(r'[^a-z0-9]+', '-', name)}.glb", blob, command)

    def vrml(self) -> None:
        k = "vrml"
        command = lambda p: ["face", "info", p]
        self.add(k, "control (tests/data/face/tiny.wrl)", command(str(self.data / "face/tiny.wrl")), [], expect_ok=True)
        shape = "Shape { geometry IndexedFaceSet { coord Coordinate { point [ %s ] } coordIndex [ %s ] } }"
        head = "#VRML V2.0 utf8\n"
        ok = shape % ("0 0 0, 1 0 0, 0 1 0", "0 1 2 -1")
        bad = {
            "100,000 nested Transforms": head + "Transform { children [ " * 100000 + ok + " ] }" * 100000,
            "DEF that USEs itself": head + "DEF A Transform { children [ USE A ] }\n",
            "USE of a name never defined": head + "Transform { children [ USE NOPE ] }\n",
            "point nan": head + shape % ("nan 0 0, 1 0 0, 0 1 0", "0 1 2 -1"),
            "point inf": head + shape % ("inf 0 0, 1 0 0, 0 1 0", "0 1 2 -1"),
            "point 1e39": head + shape % ("1e39 0 0, 1 0 0, 0 1 0", "0 1 2 -1"),
            "translation 1e39": head + "Transform { translation 1e39 0 0 children [ " + ok + " ] }",
            "scale nan": head + "Transform { scale nan 1 1 children [ " + ok + " ] }",
            "rotation inf": head + "Transform { rotation 0 1 0 inf children [ " + ok + " ] }",
            "index past the points": head + shape % ("0 0 0, 1 0 0, 0 1 0", "0 1 7 -1"),
            "index 2^64": head + shape % ("0 0 0, 1 0 0, 0 1 0", "0 1 18446744073709551617 -1"),
            "index -7": head + shape % ("0 0 0, 1 0 0, 0 1 0", "0 1 -7 -1"),
            "point of two numbers": head + shape % ("0 0", "0 1 2 -1"),
            "unclosed bracket": head + "Transform { children [ " + ok,
            "unclosed brace": head + "Shape { geometry IndexedFaceSet { coord Coordinate { point [ 0 0 0",
            "no header": ok,
            "binary garbage": head + self.garbage(3000).decode("latin-1"),
            "huge line (4 MB)": head + shape % (", ".join(["0 0 0"] * 300000), "0 1 2 -1"),
            "not UTF-8 DEF name": (head + "DEF \xff\xfe Transform { children [ " + ok + " ] }").encode("latin-1"),
            "empty file": "",
        }
        for name, text in bad.items():
            self.bad_file(k, name, f"vrml/{re.sub(r'[^a-z0-9]+', '-', name)}.wrl", text, command)

    def xface(self) -> None:
        k = "fdp-xml"
        tiny = (self.data / "face/tiny.fdp").read_text()
        wrl = (self.data / "face/tiny.wrl").read_text()
        self.write("fdp/tiny.wrl", wrl)
        command = lambda p: ["face", "info", p]
        self.bad_file(k, "control (tests/data/face/tiny.fdp)", "fdp/control.fdp", tiny, command)
        self.cases[-1].expect_ok, self.cases[-1].names = True, []
        bad = {
            "FAPU ES0 nan": tiny.replace('ES0="10.24"', 'ES0="nan"'),
            "FAPU ES0 inf": tiny.replace('ES0="10.24"', 'ES0="inf"'),
            "FAPU ES0 -5": tiny.replace('ES0="10.24"', 'ES0="-5"'),
            "FAPU ES0 text": tiny.replace('ES0="10.24"', 'ES0="abc"'),
            "index 2^64": tiny.replace('index="1"', 'index="18446744073709551617"'),
            "indices past the mesh": tiny.replace("<indices>0 1 </indices>", "<indices>0 99 </indices>"),
            "indices negative": tiny.replace("<indices>0 1 </indices>", "<indices>0 -1 </indices>"),
            "influence weight nan": tiny.replace('weight="0.2"', 'weight="nan"'),
            "pivot inf": tiny.replace('pivotX="5.5"', 'pivotX="inf"'),
            "mesh file missing": tiny.replace('file="tiny.wrl"', 'file="no-such.wrl"'),
            "mesh file the .fdp itself": tiny.replace('file="tiny.wrl"', 'file="self.fdp"'),
            "unclosed element": tiny[: len(tiny) // 2],
            "nested 100,000 deep": tiny.replace("<xfdp>", "<xfdp>" + "<a>" * 100000 + "</a>" * 100000),
            "entity expansion": '<?xml version="1.0"?>\n<!DOCTYPE x [<!ENTITY a "aaaaaaaaaa"><!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">]>\n' + tiny.split("?>", 1)[1].replace('alias="Rest"', 'alias="&b;"'),
            "binary garbage": self.garbage(2000),
            "empty file": "",
        }
        for name, text in bad.items():
            fn = "self.fdp" if name == "mesh file the .fdp itself" else f"{re.sub(r'[^a-z0-9]+', '-', name)}.fdp"
            self.bad_file(k, name, f"fdp/{fn}", text, command)

    def json_docs(self) -> None:
        obj = str(self.data / "face/tiny.obj")
        sidecar = (self.data / "face/tiny.fdp.json").read_text()
        command = lambda p: ["face", "info", obj, "--fdp-sidecar", p]
        k = "fdp-sidecar"
        self.bad_file(k, "control (tests/data/face/tiny.fdp.json)", "sidecar/control.fdp.json", sidecar, command)
        self.cases[-1].expect_ok, self.cases[-1].names = True, []
        for name, text, field in self.json_classes(sidecar, '"vertex": 1', "vertex"):
            self.bad_file(k, name, f"sidecar/{re.sub(r'[^a-z0-9]+', '-', name)}.json", text, command, [field] if field else [])
        # landmarks
        k = "landmarks"
        model = str(self.data / "face/tiny.obj")
        command = lambda p: ["face", "place-fdp", model, "--landmarks", p, "-o", self.o("placed.fdp.json")]
        for name, text in {
            "67 landmarks": json.dumps([0] * 67),
            "landmark -1": json.dumps([-1] + [0] * 67),
            "landmark past the mesh": json.dumps([99999] + [0] * 67),
            "landmark 2^64": "[18446744073709551617" + ", 0" * 67 + "]",
            "landmark 1e999": "[1e999" + ", 0" * 67 + "]",
            "landmark 0.5": json.dumps([0.5] + [0] * 67),
            "landmark text": json.dumps(["a"] + [0] * 67),
            "nested 100,000 deep": "[" * 100000 + "]" * 100000,
            "object without idx_to_landmark_verts": json.dumps({"other": [0] * 68}),
            "duplicate key": '{"idx_to_landmark_verts": [' + ",".join(["0"] * 68) + '], "idx_to_landmark_verts": []}',
            "truncated": json.dumps([0] * 68)[:50],
            "binary garbage": self.garbage(1000),
            "empty file": "",
        }.items():
            self.bad_file(k, name, f"landmarks/{re.sub(r'[^a-z0-9]+', '-', name)}.json", text, command)
        # timings
        k = "timings"
        wav = self.wav_bytes(16000, 1, 16, 1600)
        wav_path = self.write("timings/quiet.wav", wav)
        good = {"duration": 0.1, "phonemes": [{"phoneme": "b", "start": 0.01, "end": 0.05, "viseme": 1}]}
        command = lambda p: ["speech", "animate", "--wav", wav_path, "--timings", p, "--fap", self.o("t.fap")]
        self.bad_file(k, "control (one phoneme)", "timings/control.json", json.dumps(good), command)
        self.cases[-1].expect_ok, self.cases[-1].names = True, []
        for name, text, field in self.json_classes(json.dumps(good), '"viseme": 1', "viseme"):
            self.bad_file(k, name, f"timings/{re.sub(r'[^a-z0-9]+', '-', name)}.json", text, command, [field] if field else [])
        for name, change, field in (
            ("viseme 99", {"viseme": 99}, "viseme"), ("viseme -1", {"viseme": -1}, "viseme"),
            ("start after end", {"start": 0.09, "end": 0.02}, "end"), ("start -5", {"start": -5}, "start"),
            ("end 1e300", {"end": 1e300}, "end"), ("phoneme a number", {"phoneme": 5}, "phoneme"),
        ):
            doc = json.loads(json.dumps(good))
            doc["phonemes"][0].update(change)
            self.bad_file(k, name, f"timings/{re.sub(r'[^a-z0-9]+', '-', name)}.json", json.dumps(doc), command, [field])
        many = {"duration": 0.1, "phonemes": [{"phoneme": "b", "start": 0.01, "end": 0.05, "viseme": 1}] * 200000}
        self.bad_file(k, "200,000 phonemes in 0.1 s", "timings/many.json", json.dumps(many).replace('"end": 0.05', '"end": 0.2', 1), command)
        # the emotion state of --state-in
        k = "emotion-state"
        events = str(self.repo / "config/examples/emotion-study/events-praise.yaml")
        command = lambda p: ["emotion", "simulate", "--events", events, "--csv", self.o("s.csv"), "--state-in", p]
        for name, text in {
            "emotion a string": '{"emotion": "x"}',
            "nested 100,000 deep": "[" * 100000 + "]" * 100000,
            "number 1e999": '{"emotion": {"joy": 1e999}}',
            "truncated": '{"emotion": {"joy": 0.',
            "binary garbage": self.garbage(500),
            "empty file": "",
        }.items():
            self.bad_file(k, name, f"state/{re.sub(r'[^a-z0-9]+', '-', name)}.json", text, command)

    def json_classes(self, good: str, number: str, field: str):
        """The JSON classes on a good document, `number` a `"key": N` in it."""
        key = number.split(":")[0]
        yield "nested 100,000 deep", "[" * 100000 + "]" * 100000, ""
        yield "nested objects 100,000 deep", '{"a":' * 100000 + "1" + "}" * 100000, ""
        yield f"{field} 1e999", good.replace(number, f"{key}: 1e999", 1), field
        yield f"{field} -1e999", good.replace(number, f"{key}: -1e999", 1), field
        yield f"{field} 2^64", good.replace(number, f"{key}: 18446744073709551617", 1), field
        yield f"{field} a string", good.replace(number, f'{key}: "1"', 1), field
        yield f"{field} null", good.replace(number, f"{key}: null", 1), field
        yield f"{field} NaN literal", good.replace(number, f"{key}: NaN", 1), ""
        yield f"duplicate {field}", good.replace(number, f"{number}, {number}", 1), field
        yield "truncated", good[: len(good) // 2], ""
        yield "trailing garbage", good + " }", ""
        yield "not UTF-8", good.encode().replace(b'"', b'"\xff', 1), ""
        yield "binary garbage", self.garbage(1000), ""
        yield "empty file", "", ""
        yield "huge string (4 MB)", good.replace("{", '{"zz": "' + "x" * (4 << 20) + '", ', 1), ""

    # --- audio ---------------------------------------------------------------------------------
    @staticmethod
    def wav_bytes(rate, channels, bits, frames, fmt_tag=1, data=None, data_size=None, riff_size=None, fmt_size=16):
        block = channels * bits // 8
        payload = data if data is not None else b"\0" * (frames * block)
        fmt = struct.pack("<HHIIHH", fmt_tag, channels, rate, (rate * block) & 0xFFFFFFFF, block & 0xFFFF, bits)
        fmt = fmt + b"\0" * (fmt_size - 16) if fmt_size >= 16 else fmt[:fmt_size]
        body = b"WAVE" + b"fmt " + struct.pack("<I", fmt_size) + fmt
        body += b"data" + struct.pack("<I", data_size if data_size is not None else len(payload)) + payload
        return b"RIFF" + struct.pack("<I", riff_size if riff_size is not None else len(body)) + body

    def audio(self, tools: dict[str, bool]) -> None:
        k = "wav"
        command = lambda p: ["speech", "animate", "--wav", p, "--text", "hello", "--fap", self.o("a.fap")]
        w = self.wav_bytes
        good = w(16000, 1, 16, 8000, data=b"".join(struct.pack("<h", 8000 if (i // 20) % 2 else -8000) for i in range(8000)))
        self.bad_file(k, "control (0.5 s of a 400 Hz square wave)", "audio/control.wav", good, command)
        self.cases[-1].expect_ok, self.cases[-1].names = True, []
        nan_float = w(16000, 1, 32, 800, fmt_tag=3, data=struct.pack("<f", float("nan")) * 800)
        inf_float = w(16000, 1, 32, 800, fmt_tag=3, data=struct.pack("<f", float("inf")) * 800)
        for name, blob in {
            "RIFF size 2^32-1 (silence: the aligner's error names no file)": w(16000, 1, 16, 100, riff_size=0xFFFFFFFF),
            "fmt size 2^32-1": good[:16] + struct.pack("<I", 0xFFFFFFFF) + good[20:],
            "0 channels": w(16000, 0, 16, 100),
            "65535 channels": w(16000, 65535, 16, 1),
            "rate 0": w(0, 1, 16, 100),
            "rate 2^32-1": w(0xFFFFFFFF, 1, 16, 100),
            "7 bits": w(16000, 1, 7, 100),
            "format tag 0x55 (MP3 in WAV)": w(16000, 1, 16, 100, fmt_tag=0x55),
            "fmt chunk of 8 bytes": w(16000, 1, 16, 100, fmt_size=8),
            "no data chunk": good[:36],
            "ends inside the header": good[:20],
            "float samples nan": nan_float,
            "float samples inf": inf_float,
            "binary garbage": b"RIFF" + self.garbage(3000),
            "empty file": b"",
            "text file named .wav": b"hello world\n",
        }.items():
            self.bad_file(k, name, f"audio/{re.sub(r'[^a-z0-9]+', '-', name)}.wav", blob, command,
                          known="speech::alignText's error names no file" if name.startswith("RIFF size") else "")
        # libsndfile formats: garbage and truncation behind each extension
        for ext in ("flac", "ogg", "mp3", "opus", "aiff"):
            self.bad_file(f"audio:{ext}", "binary garbage", f"audio/garbage.{ext}", self.garbage(3000), command)
            self.bad_file(f"audio:{ext}", "a WAV cut to 30 bytes", f"audio/wav-cut.{ext}", good[:30], command)
            self.bad_file(f"audio:{ext}", "empty file", f"audio/empty.{ext}", b"", command)
        if tools.get("sox"):
            import subprocess

            src = self.write("audio/tone.wav", w(16000, 1, 16, 4000, data=b"".join(
                struct.pack("<h", int(8000 * ((i // 20) % 2 * 2 - 1))) for i in range(4000))))
            for ext in ("flac", "ogg"):
                target = self.dir / f"audio/tone.{ext}"
                subprocess.run(["sox", src, str(target)], check=True, capture_output=True)
                blob = target.read_bytes()
                self.add(f"audio:{ext}", "control (a quarter second, sox)", command(str(target)), [], expect_ok=True)
                self.bad_file(f"audio:{ext}", "cut at a third", f"audio/cut.{ext}", blob[: len(blob) // 3], command)
                self.bad_file(f"audio:{ext}", "header only", f"audio/head.{ext}", blob[:60], command)
                flipped = bytearray(blob)
                for i in range(60, len(flipped), 97):
                    flipped[i] ^= 0xFF
                self.bad_file(f"audio:{ext}", "every 97th byte flipped", f"audio/flipped.{ext}", bytes(flipped), command)
        self.add(k, "missing file", command(str(self.dir / "audio/missing.wav")), [str(self.dir / "audio/missing.wav")])
        (self.dir / "audio/folder.wav").mkdir(parents=True, exist_ok=True)
        self.add(k, "a folder", command(str(self.dir / "audio/folder.wav")), [str(self.dir / "audio/folder.wav")])
        render = lambda p: ["render", str(self.data / "fap/example.fap"), "--model", "procedural", "--wav", p, "-o",
                            self.o("r.mp4")]
        self.bad_file("wav:render", "binary garbage", "audio/render-garbage.wav", b"RIFF" + self.garbage(3000), render)

    # --- text, SSML, marks ---------------------------------------------------------------------
    def text(self) -> None:
        say = lambda t, *more: ["speech", "say", t, "--fap", self.o("s.fap"), "--wav", self.o("s.wav"), *more]
        k = "ssml"
        self.add(k, "control", say("<speak>Hello <break time=\"100ms\"/> there.</speak>", "--ssml"), [], expect_ok=True)
        for name, text, field in (
            ("audio element", '<speak><audio src="x.wav"/></speak>', "audio"),
            ("audio element with a remote src", '<speak><audio src="http://127.0.0.1:1/x.wav">x</audio></speak>', "audio"),
            ("unclosed element", "<speak>unclosed", "SSML"),
            ("nested s 15,000 deep", "<speak>" + "<s>" * 15000 + "x" + "</s>" * 15000 + "</speak>", ""),
            ("entity expansion", '<?xml version="1.0"?><!DOCTYPE s [<!ENTITY a "aaaaaaaaaa">]><speak>&a;</speak>', ""),
            ("unknown entity", "<speak>&nope;</speak>", ""),
            ("break time nan", '<speak>a <break time="nans"/> b</speak>', "time"),
            ("break time 1e9 s", '<speak>a <break time="1000000000s"/> b</speak>', "time"),
            ("break time -1 s", '<speak>a <break time="-1s"/> b</speak>', "time"),
            ("prosody rate 1e9", '<speak><prosody rate="1000000000%">a</prosody></speak>', "rate"),
            ("say-as unknown", '<speak><say-as interpret-as="x">1</say-as></speak>', ""),
            ("unknown element", "<speak><frobnicate/>x</speak>", "frobnicate"),
            ("voice element", '<speak><voice name="no-such">x</voice></speak>', "voice"),
            ("mark element with a huge name", '<speak><mark name="' + "x" * 100000 + '"/>x</speak>', ""),
            ("not UTF-8", "<speak>\udcff\udcfe</speak>", "UTF-8"),
        ):
            self.add(k, name, say(text, "--ssml"), [field] if field else [])
        k = "text"
        self.add(k, "control", say("Hello there."), [], expect_ok=True)
        self.add(k, "not UTF-8", say("caf\udce9"), ["UTF-8"])
        self.add(k, "empty text", say(""), ["TEXT"])
        self.add(k, "only spaces and line breaks", say(" \n\t "), ["TEXT"])
        k = "marks"
        mk = lambda t: ["say", t, "-o", self.o("m.mp4"), "--model", "procedural", "--size", "64"]
        self.add(k, "control", mk("Hi [nod] there."), [], expect_ok=True, timeout=60)
        for name, text, field in (
            ("unknown mark", "hi [wave]", "[wave]"), ("intensity nan", "hi [joy nan]", "nan"),
            ("intensity inf", "hi [joy inf]", "inf"), ("intensity 2", "hi [joy 2]", "2"),
            ("intensity -1e999", "hi [joy -1e999]", "1e999"), ("pause nan", "hi [pause nan] there", "nan"),
            ("pause 1e9", "hi [pause 1000000000] there", "1000000000"), ("pause -1", "hi [pause -1] there", "-1"),
            ("unclosed mark", "hi [joy 0.5", "["), ("nested brackets 50,000", "hi " + "[" * 50000, "["),
            ("mark with 3 words", "hi [joy 0.5 0.5]", ""), ("empty mark", "hi [] there", "[]"),
        ):
            self.add(k, name, mk(text), [field] if field else [])

    # --- scripts -------------------------------------------------------------------------------
    def scripts(self) -> None:
        k = "script"
        check = lambda p: ["script", "check", p]
        run = lambda p, *more: ["script", "run", p, "-o", self.o("run.fap"), *more]
        base = "name: s\nstart: a\nscenes:\n  a:\n    on_enter:\n      - say: \"hi\"\n    triggers:\n      - input: \"%s\"\n        do:\n          - say: \"yes\"\n"
        self.bad_file(k, "control", "script/control.yaml", base % "yes", check)
        self.cases[-1].expect_ok, self.cases[-1].names = True, []
        for name, pattern, field in (
            ("trigger of 50,000 nested parentheses", "(" * 50000 + "a" + ")" * 50000, "input"),
            ("trigger unbalanced", "(a", "input"),
            ("trigger backreference", "(a)\\\\1", "input"),
            ("trigger of 1 MB", "a" * (1 << 20), "input"),
            ("trigger repeat {1000}{1000}", "(a{1000}){1000}", "input"),
        ):
            self.bad_file(k, name, f"script/{re.sub(r'[^a-z0-9]+', '-', name)}.yaml", base % pattern, check, [field])
        slow = self.write("script/slow-pattern.yaml", base % "(a|aa)*c")
        self.add(k, "(a|aa)*c against 40 a's (control: RE2 answers at once)", run(slow, "--input", "a" * 40), [],
                 expect_ok=True, timeout=60)
        dotplus = self.write("script/dot-plus.yaml", base % ".+")
        self.add(k, "a 30,000-character input against .+ (control)", run(dotplus, "--input", "x" * 30000), [],
                 expect_ok=True, timeout=60)
        cycle = "name: s\nstart: a\nscenes:\n  a:\n    on_enter:\n      - goto: b\n  b:\n    on_enter:\n      - goto: a\n"
        self.bad_file(k, "goto cycle with no wait", "script/goto-cycle.yaml", cycle, check, ["goto"])
        self.bad_file(k, "goto cycle with no wait (run)", "script/goto-cycle-run.yaml", cycle, lambda p: run(p))
        self.bad_file(k, "goto itself", "script/goto-self.yaml",
                      "name: s\nstart: a\nscenes:\n  a:\n    on_enter:\n      - goto: a\n", check, ["goto"])
        self.bad_file(k, "start scene missing", "script/no-start.yaml",
                      "name: s\nstart: zz\nscenes:\n  a:\n    on_enter:\n      - say: hi\n", check, ["zz"])
        self.bad_file(k, "mark of an emotion the model lacks", "script/bad-mark.yaml",
                      base.replace('say: "yes"', 'say: "yes [glee 0.5]"') % "yes", lambda p: run(p), ["glee"])
        self.bad_file(k, "event desirability 1e23", "script/event-range.yaml",
                      base.replace('say: "yes"', 'event: {name: e, values: {desirability: 1e23}}') % "yes", check,
                      ["desirability"])
        self.bad_file(k, "after nan", "script/after-nan.yaml",
                      "name: s\nstart: a\nscenes:\n  a:\n    triggers:\n      - after: .nan\n        do:\n          - say: x\n",
                      check, ["after"])
        self.bad_file(k, "after -1", "script/after-neg.yaml",
                      "name: s\nstart: a\nscenes:\n  a:\n    triggers:\n      - after: -1\n        do:\n          - say: x\n",
                      check, ["after"])
        self.bad_file(k, "10,000 scenes each going to the next", "script/chain.yaml",
                      "name: s\nstart: s0\nscenes:\n" + "".join(
                          f"  s{i}:\n    on_enter:\n      - goto: s{i + 1}\n" for i in range(9999))
                      + "  s9999:\n    on_enter:\n      - goto: s0\n", check, ["goto"])

    # --- capture files -------------------------------------------------------------------------
    def capture(self) -> None:
        names = _arkit_names(self.repo)
        k = "live-link-csv"
        command = lambda p: ["capture", "import", p, "-o", self.o("c.fap")]
        header = "Timecode,BlendShapeCount," + ",".join(n[0].upper() + n[1:] for n in names) + ",HeadYaw,HeadPitch,HeadRoll"
        row = lambda w, extra="0,0,0": f"00:00:00:00.000,52," + ",".join([w] * 52) + "," + extra
        good = header + "\n" + row("0.1") + "\n" + row("0.2") + "\n"
        self.bad_file(k, "control (two frames)", "capture/control.csv", good, command)
        self.cases[-1].expect_ok, self.cases[-1].names = True, []
        for name, text, field in (
            ("weight nan", header + "\n" + row("nan") + "\n", "nan"),
            ("weight inf", header + "\n" + row("inf") + "\n", "inf"),
            ("weight 2", header + "\n" + row("2") + "\n", "2"),
            ("weight text", header + "\n" + row("abc") + "\n", "abc"),
            ("head yaw nan", header + "\n" + row("0.1", "nan,0,0") + "\n", "nan"),
            ("head yaw 1e39", header + "\n" + row("0.1", "1e39,0,0") + "\n", "1e39"),
            ("row of 3 cells", header + "\n0,1,2\n", ""),
            ("row cut mid-way", header + "\n" + row("0.1")[:100], ""),
            ("unknown column", header + ",Frobnicate\n" + row("0.1") + ",0\n", "Frobnicate"),
            ("a blendshape missing", header.replace(",JawOpen", "") + "\n" + row("0.1")[:-6] + "\n", "jawOpen"),
            ("duplicate column", header + ",JawOpen\n" + row("0.1") + ",0\n", "JawOpen"),
            ("header only", header + "\n", ""),
            ("huge line (4 MB)", header + "\n" + "0," * (2 << 20) + "\n", ""),
            ("not UTF-8 header", (header.replace("Timecode", "Time\xffcode") + "\n" + row("0.1") + "\n").encode("latin-1"), ""),
            ("binary garbage", self.garbage(2000), ""),
            ("empty file", "", ""),
        ):
            self.bad_file(k, name, f"capture/{re.sub(r'[^a-z0-9]+', '-', name)}.csv", text, command, [field] if field else [])
        # optical markers (TRC) on the default head
        markers_map = self.repo / "config/examples/capture/markers-27.yaml"
        markers = re.findall(r"^  (\w+): \"", markers_map.read_text(), re.M)
        stable = re.search(r"stable: \[(.*)\]", markers_map.read_text()).group(1).split(", ")
        allm = markers + [s for s in stable if s not in markers]
        rng = random.Random(3)
        pos = {m: (rng.uniform(-80, 80), rng.uniform(-80, 80), rng.uniform(-40, 40)) for m in allm}

        def trc(frames=3, num_frames=None, cell=None, rows=None):
            lines = ["PathFileType\t4\t(X/Y/Z)\ttake.trc",
                     "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames",
                     f"60\t60\t{num_frames if num_frames is not None else frames}\t{len(allm)}\tmm\t60\t1\t{frames}",
                     "Frame#\tTime\t" + "\t\t\t".join(allm),
                     "\t\t" + "\t".join(f"X{i + 1}\tY{i + 1}\tZ{i + 1}" for i in range(len(allm)))]
            for f in range(frames if rows is None else rows):
                cells = [str(f + 1), f"{f / 60:.4f}"]
                for m in allm:
                    x, y, z = pos[m]
                    cells += [f"{x + f * 0.1:.3f}", f"{y:.3f}", f"{z:.3f}"]
                if cell and f == 0:
                    cells[2] = cell
                lines.append("\t".join(cells))
            return "\n".join(lines) + "\n"

        k = "markers-trc"
        command = lambda p: ["capture", "import", p, "--model", "default", "--markers", str(markers_map), "-o", self.o("m.fap")]
        self.bad_file(k, "control (three frames)", "capture/control.trc", trc(), command, timeout=60)
        self.cases[-1].expect_ok, self.cases[-1].names = True, []
        for name, text, field in (
            ("a coordinate inf", trc(cell="inf"), "inf"),
            ("a coordinate 1e39", trc(cell="1e39"), "1e39"),
            ("a coordinate text", trc(cell="abc"), "abc"),
            ("header cut after line 3", "\n".join(trc().split("\n")[:3]) + "\n", ""),
            ("binary garbage", self.garbage(2000), ""),
            ("empty file", "", ""),
        ):
            self.bad_file(k, name, f"capture/{re.sub(r'[^a-z0-9]+', '-', name)}.trc", text, command,
                          [field] if field else [], timeout=60)
        self.add(k, "neutral frame past the take", command(str(self.dir / "capture/control.trc")) + ["--neutral-frame", "99"],
                 ["neutral frame"], timeout=60)

    # --- influence table -----------------------------------------------------------------------
    def influence_table(self) -> None:
        k = "influence-table"
        table = self.dumps["influence-table"]
        command = lambda p: ["face", "pose", "procedural", "--table", p, "--fap", "3=100"]
        self.bad_file(k, "control (mien face influence procedural -o)", "table/control.influence", table, command)
        self.cases[-1].expect_ok, self.cases[-1].names = True, []
        lines = table.splitlines()
        numbers = [i for i, line in enumerate(lines) if re.search(r"\d", line) and not line.startswith("#")]
        known = {"a weight nan": "face::readInfluenceTable reads a NaN weight (face/influence_table.cpp)"}
        for name, text in {
            "cut in half": table[: len(table) // 2],
            "first counted line's count 10^12": "\n".join(
                lines[: numbers[1]] + [re.sub(r"\d+", "1000000000000", lines[numbers[1]], count=1)] + lines[numbers[1] + 1 :]),
            "a weight nan": "\n".join(lines[:-1] + [re.sub(r"\d+\.\d+", "nan", lines[-1], count=1)]),
            "binary garbage": self.garbage(2000),
            "empty file": "",
        }.items():
            self.bad_file(k, name, f"table/{re.sub(r'[^a-z0-9]+', '-', name)}.influence", text, command,
                          known=known.get(name, ""))

    # --- flags of every command ----------------------------------------------------------------
    def flags(self) -> None:
        fap = str(self.data / "fap/example.fap")
        obj = str(self.data / "face/tiny.obj")
        folder = self.dir / "flags/folder"
        folder.mkdir(parents=True, exist_ok=True)
        unwritable = "/proc/mien-cannot-write/out"
        events = str(self.repo / "config/examples/emotion-study/events-praise.yaml")
        numeric = {
            # command, the numeric option, the option as named in the error, the rest
            "behave --seconds": (["behave", "-o", self.o("b.fap")], "--seconds"),
            "behave --liveliness": (["behave", "-o", self.o("b.fap"), "--seconds", "0.2"], "--liveliness"),
            "behave --seed": (["behave", "-o", self.o("b.fap"), "--seconds", "0.2"], "--seed"),
            "behave --fps": (["behave", "-o", self.o("b.fap"), "--seconds", "0.2"], "--fps"),
            "emotion simulate --rate": (["emotion", "simulate", "--events", events, "--csv", self.o("e.csv")], "--rate"),
            "emotion simulate --duration": (["emotion", "simulate", "--events", events, "--csv", self.o("e.csv")], "--duration"),
            "speech say --rate": (["speech", "say", "hi", "--fap", self.o("s.fap"), "--wav", self.o("s.wav")], "--rate"),
            "speech say --pitch": (["speech", "say", "hi", "--fap", self.o("s.fap"), "--wav", self.o("s.wav")], "--pitch"),
            "speech say --fps": (["speech", "say", "hi", "--fap", self.o("s.fap"), "--wav", self.o("s.wav")], "--fps"),
            "fap encode --quant": (["fap", "encode", fap, "-o", self.o("e.stream")], "--quant"),
            "fap encode --intra": (["fap", "encode", fap, "-o", self.o("e.stream")], "--intra"),
            "face pose --frame": (["face", "pose", "procedural", "--fap-file", fap], "--frame"),
            "render --width": (["render", fap, "--model", "procedural", "-o", self.o("r.mp4")], "--width"),
            "render --crf": (["render", fap, "--model", "procedural", "-o", self.o("r.mp4")], "--crf"),
            "render --fps": (["render", fap, "--model", "procedural", "-o", self.o("r.mp4")], "--fps"),
            "render --msaa": (["render", fap, "--model", "procedural", "-o", self.o("r.mp4")], "--msaa"),
            "say --size": (["say", "hi", "-o", self.o("s.mp4")], "--size"),
            "say --fps": (["say", "hi", "-o", self.o("s.mp4")], "--fps"),
            "script run --gap": (["script", "run", str(self.repo / "config/scripts/quiz.yaml")], "--gap"),
            "script run --seconds": (["script", "run", str(self.repo / "config/scripts/quiz.yaml")], "--seconds"),
            "serve --port": (["serve", "--stdio"], "--port"),
            "serve --fps": (["serve", "--stdio"], "--fps"),
            "serve --frames": (["serve", "--stdio"], "--frames"),
            "capture import --fps": (["capture", "import", str(self.dir / "capture/control.csv"), "-o", self.o("c.fap")], "--fps"),
            "capture import --neutral-frame": (["capture", "import", str(self.dir / "capture/control.csv"), "-o", self.o("c.fap")], "--neutral-frame"),
            "face fit-springs --neighbours": (["face", "fit-springs", obj, "--poses", str(folder), "-o", self.o("s.yaml")], "--neighbours"),
            "face fit-springs --ridge": (["face", "fit-springs", obj, "--poses", str(folder), "-o", self.o("s.yaml")], "--ridge"),
            "speech train-pca --variance": (["speech", "train-pca", fap, "-o", self.o("p.json")], "--variance"),
            "speech train-pca --max-components": (["speech", "train-pca", fap, "-o", self.o("p.json")], "--max-components"),
            "view --max-seconds": (["view", "--audio-device", "none"], "--max-seconds"),
            "view --size": (["view", "--audio-device", "none", "--max-seconds", "0.1"], "--size"),
        }
        for label, (args, option) in numeric.items():
            for value in ("", "nan", "-inf", "-5", "1e999", "99999999999999999999", "abc"):
                self.add(f"flags:{label.split(' -')[0]}", f"{option} {value!r}", args + [option, value], [option])
        # --fap of face pose and --emotion of say
        for value in ("3=", "=5", "3=nan", "3=inf", "3=1e999", "0=1", "69=1", "3=1=2", "x=1", "-1=1", ""):
            self.add("flags:face pose", f"--fap {value!r}", ["face", "pose", "procedural", "--fap", value], ["--fap"])
        for value in ("joy=nan", "joy=inf", "joy=-1e999", "joy", "=0.5", "joy=0.5,,", "joy=0.5,joy=0.6", ""):
            self.add("flags:speech say", f"--emotion {value!r}",
                     ["speech", "say", "hi", "--fap", self.o("s.fap"), "--wav", self.o("s.wav"), "--emotion", value],
                     ["emotion"], known="an expression without =VALUE, or named twice, is taken (agent/cli/speech.cpp)"
                     if value in ("joy", "joy=0.5,joy=0.6") else "")
        # files: missing, a folder, unwritable outputs, duplicate flags
        files = {
            "behave --config": ["behave", "-o", self.o("b.fap"), "--seconds", "0.2", "--config"],
            "serve --config": ["serve", "--stdio", "--config"],
            "serve --script": ["serve", "--stdio", "--script"],
            "emotion simulate --events": ["emotion", "simulate", "--csv", self.o("e.csv"), "--events"],
            "emotion simulate --model": ["emotion", "simulate", "--events", events, "--csv", self.o("e.csv"), "--model"],
            "emotion simulate --personality": ["emotion", "simulate", "--events", events, "--csv", self.o("e.csv"), "--personality"],
            "face pose --springs": ["face", "pose", "default", "--fap", "3=100", "--springs"],
            "face pose --table": ["face", "pose", "procedural", "--fap", "3=100", "--table"],
            "face info --fdp-sidecar": ["face", "info", obj, "--fdp-sidecar"],
            "face influence --overrides": ["face", "influence", "procedural", "--overrides"],
            "capture import --arkit-map": ["capture", "import", str(self.dir / "capture/control.csv"), "-o", self.o("c.fap"), "--arkit-map"],
            "speech train-visemes": ["speech", "train-visemes", "-o", self.o("v.json")],
            "render --wav": ["render", fap, "--model", "procedural", "-o", self.o("r.mp4"), "--wav"],
            "render --model": ["render", fap, "-o", self.o("r.mp4"), "--model"],
            "say --model": ["say", "hi", "-o", self.o("s.mp4"), "--model"],
            "fap export-gltf --model": ["fap", "export-gltf", fap, "-o", self.o("x.glb"), "--model"],
            "face make-default --ict": ["face", "make-default", "-o", self.o("d.obj"), "--ict"],
            "face fit-arkit --ict": ["face", "fit-arkit", "-o", self.o("a.yaml"), "--ict"],
        }
        missing = str(self.dir / "flags/no-such-file.yaml")
        empty_folder = self.dir / "flags/empty-folder"
        empty_folder.mkdir(exist_ok=True)
        for label, args in files.items():
            kind = f"flags:{label.split(' -')[0]}"
            self.add(kind, f"{label.split(' ')[-1]} a missing file", args + [missing], [missing])
            target = str(empty_folder) if label.endswith("--ict") else str(folder)
            self.add(kind, f"{label.split(' ')[-1]} a folder", args + [target], [target])
            self.add(kind, f"{label.split(' ')[-1]} empty", args + [""], [])
        outputs = {
            "fap encode -o": ["fap", "encode", fap, "-o"],
            "fap decode -o": ["fap", "decode", str(self.out / "control.stream"), "-o"],
            "behave -o": ["behave", "--seconds", "0.2", "-o"],
            "emotion simulate --csv": ["emotion", "simulate", "--events", events, "--csv"],
            "emotion simulate --plot": ["emotion", "simulate", "--events", events, "--csv", self.o("e.csv"), "--plot"],
            "emotion simulate --state-out": ["emotion", "simulate", "--events", events, "--csv", self.o("e.csv"), "--state-out"],
            "speech say --fap": ["speech", "say", "hi", "--wav", self.o("s.wav"), "--fap"],
            "speech say --wav": ["speech", "say", "hi", "--fap", self.o("s.fap"), "--wav"],
            "speech say --timings": ["speech", "say", "hi", "--fap", self.o("s.fap"), "--wav", self.o("s.wav"), "--timings"],
            "face influence -o": ["face", "influence", "procedural", "-o"],
            "face pose --obj": ["face", "pose", "procedural", "--fap", "3=100", "--obj"],
            "face pose --fdp-json": ["face", "pose", "procedural", "--fap", "3=100", "--fdp-json"],
            "face fit-faps -o": ["face", "fit-faps", str(self.repo / "config/faces/ict_head.obj"), "--pose", str(self.repo / "config/faces/ict_head.obj"), "-o"],
            "fap export-gltf -o": ["fap", "export-gltf", fap, "--model", "procedural", "-o"],
            "capture import -o": ["capture", "import", str(self.dir / "capture/control.csv"), "-o"],
            "speech train-pca -o": ["speech", "train-pca", fap, "-o"],
            "script run -o": ["script", "run", str(self.dir / "script/control.yaml"), "-o"],
            "render -o": ["render", fap, "--model", "procedural", "-o"],
            "render --png-dir": ["render", fap, "--model", "procedural", "-o", self.o("r.mp4"), "--png-dir"],
            "say -o": ["say", "hi", "--model", "procedural", "--size", "64", "-o"],
        }
        for label, args in outputs.items():
            kind = f"flags:{label.rsplit(' ', 1)[0].split(' -')[0]}"
            ext = {"--csv": ".csv", "--plot": ".svg", "--state-out": ".json", "--timings": ".json", "--obj": ".obj",
                   "--fdp-json": ".json", "--wav": ".wav", "--png-dir": ""}.get(label.split(" ")[-1], "")
            if not ext:
                ext = {"fap encode": ".stream", "face influence": ".influence", "fap export-gltf": ".glb",
                       "speech train-pca": ".json", "render": ".mp4", "say": ".mp4", "script run": ".fap"}.get(
                    label.rsplit(" ", 1)[0], ".fap")
            path = unwritable + ext
            self.add(kind, f"{label.split(' ')[-1]} in a folder that cannot exist", args + [path], [unwritable.rsplit("/", 1)[0]])
            target = str(folder) if label.endswith("--png-dir") is False else "/proc/version"
            self.add(kind, f"{label.split(' ')[-1]} a folder" if target == str(folder) else f"{label.split(' ')[-1]} a file",
                     args + [target if target != str(folder) or not ext else str(folder) + "/"], [target])
        # given twice
        for label, args in {
            "behave --seconds twice": ["behave", "-o", self.o("b.fap"), "--seconds", "1", "--seconds", "2"],
            "fap info twice the file": ["fap", "info", fap, fap],
            "render --fps twice": ["render", fap, "--model", "procedural", "-o", self.o("r.mp4"), "--fps", "25", "--fps", "30"],
            "speech say --voice twice": ["speech", "say", "hi", "--fap", self.o("s.fap"), "--wav", self.o("s.wav"),
                                         "--voice", "en", "--voice", "fr"],
            "serve --port twice": ["serve", "--stdio", "--port", "1", "--port", "2"],
            "face pose --springs and --no-springs": ["face", "pose", "default", "--fap", "3=1", "--springs",
                                                     str(self.repo / "config/faces/ict_head.springs.yaml"), "--no-springs"],
            "emotion simulate --csv twice": ["emotion", "simulate", "--events", events, "--csv", self.o("a.csv"), "--csv", self.o("b.csv")],
        }.items():
            self.add(f"flags:{label.split(' -')[0]}", label, args, [label.split(" ")[-2] if "twice" in label else "--springs"])


# Config kinds whose every key has a default: an empty file is a valid one.
OPTIONAL_KINDS = {"behaviour", "serve", "influence-overrides", "springs", "emotion-model", "emotion-personality",
                  "emotion-events", "speech-phonemes", "speech-visemes", "speech-articulation"}


def build(repo: Path, work: Path, dumps: dict[str, str], tools: dict[str, bool]) -> list[Case]:
    c = Corpus(repo, work, dumps)
    cfg = repo / "config"
    yaml_bases = {
        "behaviour": dumps["behaviour"],
        "serve": dumps["serve"],
        "influence-overrides": dumps["influence-overrides"],
        "springs": (cfg / "faces/ict_head.springs.yaml").read_text(),
        "capture-markers": (cfg / "examples/capture/markers-27.yaml").read_text(),
        "dialogue-script": (cfg / "scripts/quiz.yaml").read_text(),
        "emotion-model": (cfg / "emotion/occ.yaml").read_text(),
        "emotion-personality": (cfg / "emotion/personalities/cheerful.yaml").read_text(),
        "emotion-events": (cfg / "examples/emotion-study/events-praise.yaml").read_text(),
        "speech-phonemes": (cfg / "speech/phonemes-en.yaml").read_text(),
        "speech-visemes": (cfg / "speech/visemes.yaml").read_text(),
        "speech-articulation": (cfg / "speech/articulation.yaml").read_text(),
    }
    for kind, base in yaml_bases.items():
        c.yaml_kind(kind, base, lambda p, kind=kind: ["config", "check", kind, p])
    # the commands that read them, each with a few of the classes
    events = str(cfg / "examples/emotion-study/events-praise.yaml")
    readers = {
        "behave --config": ("behaviour", lambda p: ["behave", "-o", c.o("b.fap"), "--seconds", "0.2", "--config", p]),
        "serve --config": ("serve", lambda p: ["serve", "--stdio", "--frames", "1", "--config", p]),
        "serve --script": ("dialogue-script", lambda p: ["serve", "--stdio", "--frames", "1", "--script", p]),
        "script check": ("dialogue-script", lambda p: ["script", "check", p]),
        "emotion simulate --events": ("emotion-events", lambda p: ["emotion", "simulate", "--events", p, "--csv", c.o("e.csv")]),
        "emotion simulate --model": ("emotion-model", lambda p: ["emotion", "simulate", "--events", events, "--csv", c.o("e.csv"), "--model", p]),
        "emotion simulate --personality": ("emotion-personality", lambda p: ["emotion", "simulate", "--events", events, "--csv", c.o("e.csv"), "--personality", p]),
        "face influence --overrides": ("influence-overrides", lambda p: ["face", "influence", "procedural", "--overrides", p]),
        "capture import --markers": ("capture-markers", lambda p: ["capture", "import", str(c.dir / "capture/control.trc"), "--model", "default", "--markers", p, "-o", c.o("m.fap")]),
    }
    for label, (kind, command) in readers.items():
        base = yaml_bases[kind]
        tag = label.replace(" ", "_").replace("-", "")
        k = f"yaml:{label}"
        for name, text, extra in (
            ("unknown key", base + "\nzz_unknown_key: 1\n", ["zz_unknown_key"]),
            ("second YAML document", base + "\n---\n" + base, []),
            ("deep flow nesting (100,000)", "zz: " + "[" * 100000 + "]" * 100000 + "\n", []),
            ("binary garbage", c.garbage(2000), []),
        ):
            c.bad_file(k, name, f"readers/{tag}/{re.sub(r'[^a-z0-9]+', '-', name)}.yaml", text, command, extra, timeout=60)
    # the shipped phoneme table and viseme/PCA models, replaced through MIEN_CONFIG_DIR
    c.config_dir_files(cfg)
    c.capture()
    c.fap()
    c.fap_stream()
    c.obj()
    c.gltf()
    c.vrml()
    c.xface()
    c.json_docs()
    c.audio(tools)
    c.text()
    c.scripts()
    c.influence_table()
    c.flags()
    return c.cases


def _config_dir_files(self: Corpus, cfg: Path) -> None:
    """The models and tables mien reads from its config folder, each replaced by a bad one."""
    import shutil

    say = lambda: ["speech", "say", "hello there", "--fap", self.o("c.fap"), "--wav", self.o("c.wav")]
    animate = lambda: ["speech", "animate", "--wav", str(self.dir / "timings/quiet.wav"), "--fap", self.o("c.fap")]
    for rel, command, variants in (
        ("speech/phonemes-en.yaml", say, {"binary garbage": self.garbage(1000), "deep flow": "[" * 100000}),
        ("speech/visemes.yaml", say, {"binary garbage": self.garbage(1000), "truncated": (cfg / "speech/visemes.yaml").read_text()[:3000] + "\nx: ["}),
        ("speech/viseme_model.json", animate, None),
        ("speech/mouth_pca.json", animate, None),
    ):
        base = (cfg / rel).read_text()
        if variants is None:
            first_number = re.search(r'"(\w+)":\s*(-?\d[\d.e+-]*)', base)
            number = first_number.group(0)
            variants = {name: text for name, text, _ in self.json_classes(base, number, first_number.group(1))
                        if name in ("nested 100,000 deep", "truncated", "binary garbage", "empty file",
                                    f"{first_number.group(1)} 1e999", f"{first_number.group(1)} a string",
                                    f"duplicate {first_number.group(1)}")}
        for name, text in variants.items():
            root = self.dir / "config-dirs" / re.sub(r"[^a-z0-9]+", "-", rel + "-" + name)
            if not root.exists():
                shutil.copytree(cfg, root, ignore=shutil.ignore_patterns("*.obj", "*.springs.yaml"))
                for big in ("faces/ict_head.obj", "faces/ict_head.springs.yaml"):
                    (root / big).symlink_to(cfg / big)
            (root / rel).write_bytes(text.encode() if isinstance(text, str) else text)
            self.add(f"config-dir:{rel}", name, command(), [str(root / rel)], env={"MIEN_CONFIG_DIR": str(root)})


Corpus.config_dir_files = _config_dir_files
