#!/usr/bin/env python3
"""Writes the fuzz targets' seed corpus (corpus/<reader>/): small valid files of each format,
made here byte by byte so their content is known. Run it from anywhere; it replaces the files it
writes and leaves any other file in corpus/ alone: inputs a fuzz run found (see README,
"Fuzzing"), and run-parameters/run-phantom.json and seeds/phantom-small.json, the run.json and
seeds.json that `lumen run phantom --no-texture` writes."""
import gzip
import json
import os
import struct
import zlib

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus")


def put(reader, name, data):
    folder = os.path.join(ROOT, reader)
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def shorts(values):
    return struct.pack("<%dh" % len(values), *values)


VOXELS = [-1000 + 37 * i for i in range(12)]  # 2 x 3 x 2, values easy to tell apart


def nrrd():
    head = ("NRRD0004\ntype: short\ndimension: 3\nsizes: 2 3 2\n"
            "space: left-posterior-superior\nspace directions: (0.5,0,0) (0,0.5,0) (0,0,2)\n"
            "space origin: (-1,2.5,10)\nendian: little\n")
    put("nrrd", "raw.nrrd", (head + "encoding: raw\n\n").encode() + shorts(VOXELS))
    put("nrrd", "gzip.nrrd", (head + "encoding: gzip\n\n").encode() + gzip.compress(shorts(VOXELS), mtime=0))
    put("nrrd", "ascii.nrrd", "NRRD0004\ntype: float\ndimension: 2\nsizes: 3 2\nspacings: 1 1\n"
        "encoding: ascii\n\n1.5 2 3\n-4 5e2 6\n")
    put("nrrd", "rgb.nrrd", "NRRD0004\ntype: uchar\ndimension: 4\nsizes: 3 2 2 1\n"
        "kinds: RGB-color domain domain domain\nencoding: raw\n\n".encode() + bytes(range(12)))


def metaimage():
    head = ("ObjectType = Image\nNDims = 3\nDimSize = 2 3 2\nElementSpacing = 0.5 0.5 2\n"
            "Offset = -1 2.5 10\nTransformMatrix = 1 0 0 0 1 0 0 0 1\nElementType = MET_SHORT\n"
            "ElementByteOrderMSB = False\n")
    put("metaimage", "raw.mha", (head + "ElementDataFile = LOCAL\n").encode() + shorts(VOXELS))
    packed = zlib.compress(shorts(VOXELS))
    put("metaimage", "zlib.mha", (head + "CompressedData = True\nCompressedDataSize = %d\n"
                                  "ElementDataFile = LOCAL\n" % len(packed)).encode() + packed)
    put("metaimage", "vector.mha", "ObjectType = Image\nNDims = 2\nDimSize = 2 2\n"
        "ElementNumberOfChannels = 3\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n"
        .encode() + bytes(range(12)))


def nifti():
    header = bytearray(348)
    struct.pack_into("<i", header, 0, 348)
    struct.pack_into("<8h", header, 40, 3, 2, 3, 2, 1, 1, 1, 1)  # dim
    struct.pack_into("<hh", header, 70, 4, 16)  # datatype int16, bitpix
    struct.pack_into("<8f", header, 76, 1, 0.5, 0.5, 2, 1, 1, 1, 1)  # pixdim (qfac 1)
    struct.pack_into("<fff", header, 108, 352, 1, 0)  # vox_offset, scl_slope, scl_inter
    struct.pack_into("<B", header, 123, 2 | 8)  # xyzt_units: mm, s
    struct.pack_into("<hh", header, 252, 1, 1)  # qform_code, sform_code
    struct.pack_into("<6f", header, 256, 0, 0, 0, -1, 2.5, 10)  # quatern b c d, qoffset
    struct.pack_into("<4f", header, 280, 0.5, 0, 0, -1)  # srow_x
    struct.pack_into("<4f", header, 296, 0, 0.5, 0, 2.5)
    struct.pack_into("<4f", header, 312, 0, 0, 2, 10)
    header[344:348] = b"n+1\0"
    put("nifti", "int16.nii", bytes(header) + bytes(4) + shorts(VOXELS))


def dicom_element(group, element, vr, value):
    if isinstance(value, str):
        value = value.encode()
        if len(value) % 2:
            value += b"\0" if vr == "UI" else b" "
    tag = struct.pack("<HH", group, element) + vr.encode()
    if vr in ("OB", "OW", "OF", "SQ", "UT", "UN"):
        return tag + b"\0\0" + struct.pack("<I", len(value)) + value
    return tag + struct.pack("<H", len(value)) + value


def dicom_item(data, defined=True):
    """An item holding `data`, of defined length or closed by an item delimiter."""
    if defined:
        return struct.pack("<HHI", 0xFFFE, 0xE000, len(data)) + data
    return struct.pack("<HHI", 0xFFFE, 0xE000, 0xFFFFFFFF) + data + struct.pack("<HHI", 0xFFFE, 0xE00D, 0)


def dicom_sequence(group, element, items, defined=True, vr="SQ"):
    """A sequence of `items`, of defined length or closed by a sequence delimiter."""
    data = b"".join(items)
    tag = struct.pack("<HH", group, element) + vr.encode() + b"\0\0"
    if defined:
        return tag + struct.pack("<I", len(data)) + data
    return tag + struct.pack("<I", 0xFFFFFFFF) + data + struct.pack("<HHI", 0xFFFE, 0xE0DD, 0)


def dicom_sequences():
    """Sequences as scanners write them: a referenced image (defined lengths), a procedure code
    (undefined lengths, a nested sequence), and a private sequence of VR UN and undefined length,
    whose data set is implicit VR (CP-246)."""
    reference = dicom_item(dicom_element(0x0008, 0x1150, "UI", "1.2.840.10008.5.1.4.1.1.2") +
                           dicom_element(0x0008, 0x1155, "UI", "1.2.826.0.1.3680043.2.1125.9.1.2"))
    code = dicom_item(dicom_element(0x0008, 0x0100, "SH", "CTCHEST") +
                      dicom_element(0x0008, 0x0102, "SH", "99LUMEN") +
                      dicom_sequence(0x0008, 0x0121, [dicom_item(
                          dicom_element(0x0008, 0x0104, "LO", "chest"), defined=False)],
                          defined=False), defined=False)
    private = dicom_item(struct.pack("<HHI", 0x0009, 0x1011, 4) + b"1234", defined=False)
    return (dicom_sequence(0x0008, 0x1140, [reference]) +
            dicom_sequence(0x0008, 0x1032, [code], defined=False) +
            dicom_element(0x0009, 0x0010, "LO", "LUMEN") +
            dicom_sequence(0x0009, 0x1010, [private], defined=False, vr="UN"))


def dicom(rows, columns, intercept, name, deflated=False, sequences=False):
    """A CT slice, explicit VR little endian; deflated: the Deflated Explicit VR Little Endian
    transfer syntax, its data set a raw deflate stream (no zlib header); sequences: with the
    sequences of dicom_sequences()."""
    uid = "1.2.826.0.1.3680043.2.1125.9"
    syntax = "1.2.840.10008.1.2.1.99" if deflated else "1.2.840.10008.1.2.1"
    meta = (dicom_element(2, 1, "OB", b"\0\1") +
            dicom_element(2, 2, "UI", "1.2.840.10008.5.1.4.1.1.2") +
            dicom_element(2, 3, "UI", uid + ".1.1") +
            dicom_element(2, 0x10, "UI", syntax))
    pixels = shorts([(7 * i) % 200 - 100 for i in range(rows * columns)])
    body = b"".join([
        dicom_element(0x0008, 0x0016, "UI", "1.2.840.10008.5.1.4.1.1.2"),
        dicom_element(0x0008, 0x0018, "UI", uid + ".1.1"),
        dicom_element(0x0008, 0x0060, "CS", "CT"),
        dicom_sequences() if sequences else b"",
        dicom_element(0x0020, 0x000D, "UI", uid + ".1"),
        dicom_element(0x0020, 0x000E, "UI", uid + ".1.0"),
        dicom_element(0x0020, 0x0013, "IS", "1"),
        dicom_element(0x0020, 0x0032, "DS", "-2\\-1.5\\10"),
        dicom_element(0x0020, 0x0037, "DS", "1\\0\\0\\0\\1\\0"),
        dicom_element(0x0028, 0x0002, "US", struct.pack("<H", 1)),
        dicom_element(0x0028, 0x0004, "CS", "MONOCHROME2"),
        dicom_element(0x0028, 0x0010, "US", struct.pack("<H", rows)),
        dicom_element(0x0028, 0x0011, "US", struct.pack("<H", columns)),
        dicom_element(0x0028, 0x0030, "DS", "0.5\\0.5"),
        dicom_element(0x0028, 0x0100, "US", struct.pack("<H", 16)),
        dicom_element(0x0028, 0x0101, "US", struct.pack("<H", 16)),
        dicom_element(0x0028, 0x0102, "US", struct.pack("<H", 15)),
        dicom_element(0x0028, 0x0103, "US", struct.pack("<H", 1)),
        dicom_element(0x0028, 0x1052, "DS", str(intercept)),
        dicom_element(0x0028, 0x1053, "DS", "1"),
        dicom_element(0x7FE0, 0x0010, "OW", pixels),
    ])
    if deflated:
        packer = zlib.compressobj(9, zlib.DEFLATED, -15)
        body = packer.compress(body) + packer.flush()
    group_length = dicom_element(2, 0, "UL", struct.pack("<I", len(meta)))
    put("dicom", name, bytes(128) + b"DICM" + group_length + meta + body)


def chunk(cid, payload):
    return struct.pack("<HI", cid, 6 + len(payload)) + payload


def three_ds():
    vertices = [(0, 0, 0), (10, 0, 0), (0, 10, 0), (0, 0, 10)]
    faces = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
    vert_list = chunk(0x4110, struct.pack("<H", 4) + b"".join(struct.pack("<3f", *v) for v in vertices))
    face_list = chunk(0x4120, struct.pack("<H", 4) + b"".join(struct.pack("<4H", *f, 7) for f in faces))
    mesh = chunk(0x4000, b"tetra\0" + chunk(0x4100, vert_list + face_list))
    version = chunk(0x0002, struct.pack("<I", 3))
    put("3ds", "tetra.3ds", chunk(0x4D4D, version + chunk(0x3D3D, mesh)))
    colour = chunk(0xA020, chunk(0x0011, bytes([200, 120, 100])))
    material = chunk(0xAFFF, chunk(0xA000, b"wall\0") + colour)
    group = chunk(0x4130, b"wall\0" + struct.pack("<5H", 4, 0, 1, 2, 3))
    textured = chunk(0x4000, b"tetra\0" + chunk(0x4100, vert_list + chunk(0x4120, face_list[6:] + group)))
    put("3ds", "material.3ds", chunk(0x4D4D, version + chunk(0x3D3D, material + textured)))


def png(width, height, colour_type, depth, rows):
    def png_chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    raw = b"".join(b"\0" + row for row in rows)
    return (b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, depth, colour_type, 0, 0, 0)) +
            png_chunk(b"IDAT", zlib.compress(raw)) + png_chunk(b"IEND", b""))


def bmp24(width, height):
    stride = (3 * width + 3) & ~3
    rows = b"".join(bytes((x * 40 + y * 7) % 256 for x in range(3 * width)).ljust(stride, b"\0")
                    for y in range(height))
    header = b"BM" + struct.pack("<IHHI", 54 + len(rows), 0, 0, 54)
    info = struct.pack("<IiiHHIIiiII", 40, width, height, 1, 24, 0, len(rows), 2835, 2835, 0, 0)
    return header + info + rows


def tiff_grey(width, height):
    pixels = bytes((x * 30 + y * 50) % 256 for y in range(height) for x in range(width))
    entries = [(256, 3, 1, width), (257, 3, 1, height), (258, 3, 1, 8), (259, 3, 1, 1),
               (262, 3, 1, 1), (273, 4, 1, 8), (277, 3, 1, 1), (278, 3, 1, height),
               (279, 4, 1, len(pixels))]
    ifd_offset = 8 + len(pixels)
    ifd = struct.pack("<H", len(entries)) + b"".join(
        struct.pack("<HHII", tag, kind, count, value) if kind == 4 else
        struct.pack("<HHIHH", tag, kind, count, value, 0) for tag, kind, count, value in entries) + bytes(4)
    return b"II*\0" + struct.pack("<I", ifd_offset) + pixels + ifd


def slices():
    # First byte: format (0 PNG, 1 BMP, 2 TIFF, 3 JPEG) + 4 x (copies - 1); see FuzzSliceStack.cxx.
    grey = png(4, 3, 0, 8, [bytes(range(y * 4, y * 4 + 4)) for y in range(3)])
    rgb = png(2, 2, 2, 8, [bytes(range(6)), bytes(range(6, 12))])
    grey16 = png(2, 2, 0, 16, [struct.pack(">2H", 1000, 2000), struct.pack(">2H", 3000, 65535)])
    rgba = png(2, 1, 6, 8, [bytes(range(8))])
    put("slices", "png-grey", bytes([0 | 4 * 2]) + grey)
    put("slices", "png-rgb", bytes([0 | 4 * 1]) + rgb)
    put("slices", "png-grey16", bytes([0]) + grey16)
    put("slices", "png-rgba", bytes([0 | 4 * 1]) + rgba)
    put("slices", "bmp-rgb", bytes([1 | 4 * 1]) + bmp24(3, 2))
    put("slices", "tiff-grey", bytes([2 | 4 * 2]) + tiff_grey(4, 3))


def objbin():
    points = [0, 0, 0, 10, 0, 0, 0, 10, 0, 0, 0, 10]
    triangles = [0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3]
    tcoords = [0, 0, 1, 0, 0, 1, 1, 1]
    put("objbin", "tetra.objbin", struct.pack("<II", 4, 4) + struct.pack("<12f", *points) +
        struct.pack("<12I", *triangles) + struct.pack("<8f", *tcoords))
    put("objbin", "empty.objbin", struct.pack("<II", 0, 0))


def seeds():
    put("seeds", "phantom.json", json.dumps({"seeds": [
        {"name": "esophagus", "point": [12.5, -30.25, 180.0], "radius": 4.0},
        {"name": "stomach", "point": [40.0, 5.0, 120.5], "radius": 6.5}]}, indent=2))
    put("seeds", "no-radius.json", json.dumps({"seeds": [{"point": [0, 0, 0]}]}))


def run_parameters():
    put("run-parameters", "segmentation.json", json.dumps({
        "mode": "threshold", "lower": -1100, "upper": -400, "organ": "stomach",
        "seeds": [{"point": [1, 2, 3], "radius": 3}]}))
    put("run-parameters", "path.json", json.dumps({"plane_spacing": 5.0, "clearance": 0.3}))
    put("run-parameters", "source.json", json.dumps({"source": "phantom", "path": {"plane_spacing": 3}}))


if __name__ == "__main__":
    nrrd()
    metaimage()
    nifti()
    dicom(6, 8, -1024, "ct-int16.dcm")
    dicom(1, 1, 0, "one-pixel.dcm")
    dicom(6, 8, -1024, "ct-int16-deflated.dcm", deflated=True)
    dicom(6, 8, -1024, "ct-int16-sequences.dcm", sequences=True)
    three_ds()
    slices()
    objbin()
    seeds()
    run_parameters()
