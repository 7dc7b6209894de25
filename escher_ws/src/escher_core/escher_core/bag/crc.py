"""CRC-32 checksums for MCAP files written by rosbags (which leaves them all 0 = "not computed").

`seal(path)` fills in, in place, after the bag is closed:
- each Chunk's uncompressed_crc (CRC-32 of its uncompressed records),
- the DataEnd record's data_section_crc (CRC-32 of every byte from the file start to DataEnd),
- the Footer's summary_crc (CRC-32 from the summary start through the footer's
  summary_offset_start field),
so that readers that check CRCs (rosbags for chunks, the mcap library, Foxglove) and
`check(path)` detect changed bytes anywhere in the file.
MCAP record layout: opcode (1 byte), body length (uint64 LE), body. A Chunk body starts with
message_start_time u64, message_end_time u64, uncompressed_size u64, uncompressed_crc u32,
compression (u32 length + bytes), records (u64 length + bytes).
"""
from __future__ import annotations

import struct
import zlib
from pathlib import Path

MAGIC = b"\x89MCAP0\r\n"
OP_FOOTER, OP_CHUNK, OP_DATA_END = 0x02, 0x06, 0x0F
FOOTER_SIZE = 1 + 8 + 20  # opcode, length, summary_start, summary_offset_start, summary_crc
_CHUNK_CRC_AT = 24  # offset of uncompressed_crc in a Chunk body


def _walk(data: bytes | bytearray):
    """(opcode, body offset, body length) of each record of the data section, up to DataEnd."""
    pos = len(MAGIC)
    while pos + 9 <= len(data):
        op, length = data[pos], struct.unpack_from("<Q", data, pos + 1)[0]
        yield op, pos + 9, length
        if op in (OP_DATA_END, OP_FOOTER):
            return
        pos += 9 + length


def _chunk_records(data, body: int) -> tuple[int, bytes | None]:
    """(stored crc, uncompressed records or None when compressed) of the Chunk at body."""
    (crc,) = struct.unpack_from("<I", data, body + _CHUNK_CRC_AT)
    (clen,) = struct.unpack_from("<I", data, body + _CHUNK_CRC_AT + 4)
    compression = bytes(data[body + 32: body + 32 + clen])
    (size,) = struct.unpack_from("<Q", data, body + 32 + clen)
    start = body + 40 + clen
    return crc, (bytes(data[start: start + size]) if compression == b"" else None)


def _footer(data) -> tuple[int, int, int]:
    """(footer record offset, summary_start, stored summary_crc)."""
    at = len(data) - len(MAGIC) - FOOTER_SIZE
    summary_start, _, crc = struct.unpack_from("<QQI", data, at + 9)
    return at, summary_start, crc


def seal(path: Path) -> None:
    """Write chunk, data-section and summary CRCs into the closed MCAP file at path."""
    data = bytearray(Path(path).read_bytes())
    if data[:8] != MAGIC or data[-8:] != MAGIC:
        raise ValueError(f"{path} is not a complete MCAP file")
    for op, body, _ in _walk(data):
        if op == OP_CHUNK:
            crc, records = _chunk_records(data, body)
            if crc == 0 and records is not None:
                struct.pack_into("<I", data, body + _CHUNK_CRC_AT, zlib.crc32(records))
        elif op == OP_DATA_END:
            struct.pack_into("<I", data, body, zlib.crc32(data[: body - 9]))
    at, summary_start, _ = _footer(data)
    if summary_start:
        struct.pack_into("<I", data, at + 9 + 16, zlib.crc32(data[summary_start: at + 9 + 16]))
    Path(path).write_bytes(data)


def check(path: Path) -> list[str]:
    """Problems found by recomputing every CRC of the MCAP file at path (empty list: intact).
    A stored CRC of 0 means "not computed" and is not checked."""
    data = Path(path).read_bytes()
    if len(data) < 2 * len(MAGIC) + FOOTER_SIZE or data[-8:] != MAGIC:
        return ["no MCAP footer (truncated)"]
    problems = []
    for op, body, length in _walk(data):
        if body + length > len(data):
            problems.append(f"record at byte {body - 9} runs past the end of the file")
            break
        if op == OP_CHUNK:
            crc, records = _chunk_records(data, body)
            if crc and records is not None and zlib.crc32(records) != crc:
                problems.append(f"chunk at byte {body - 9}: CRC-32 mismatch")
        elif op == OP_DATA_END:
            (crc,) = struct.unpack_from("<I", data, body)
            if crc and zlib.crc32(data[: body - 9]) != crc:
                problems.append("data section CRC-32 mismatch (bytes changed after writing)")
    at, summary_start, crc = _footer(data)
    if crc and summary_start and zlib.crc32(data[summary_start: at + 9 + 16]) != crc:
        problems.append("summary section CRC-32 mismatch (index or statistics changed)")
    return problems
