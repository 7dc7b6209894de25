"""An MCAP file opened with the mcap library: its integrity checked, its summary, and, for a file
cut short (a writer killed before close: no summary, no footer), the complete chunks it still holds.

Integrity, without reading the file into memory:
- the data section is read once, record by record (mcap StreamReader with validate_crcs), which
  checks the DataEnd data-section CRC-32 when the writer stored one; chunk CRCs are checked by
  the mcap readers whenever a chunk is decompressed (messages, verify, recovery);
- the summary CRC-32 (Footer.summary_crc, over the summary section and the footer's first
  fields), which the mcap library writes but no mcap reader checks, is checked here.
Recovery (recover=True) walks the records of a file without a footer and builds its summary from
the complete chunks (mcap `breakup_chunk`, CRC checked); the first record cut by the end of the
file ends the scan. `Truncation` says how much it holds.
"""
from __future__ import annotations

import os
import struct
import zlib
from collections import defaultdict
from dataclasses import dataclass
from pathlib import Path

from mcap.exceptions import McapError
from mcap.reader import SeekingReader
from mcap.records import (Channel, Chunk, ChunkIndex, DataEnd, Footer, Header, Message, Metadata,
                          Schema, Statistics)
from mcap.stream_reader import CRCValidationError, StreamReader, breakup_chunk
from mcap.summary import Summary

from escher_core.bag.errors import BagError

MAGIC = b"\x89MCAP0\r\n"
_FOOTER_RECORD = 1 + 8 + 8 + 8 + 4      # opcode, length, summary_start, summary_offset_start, crc
_RECORD_LIMIT = 1 << 30                 # bytes; a longer record is a corrupted length field
# what a damaged file makes the mcap readers raise
READ_ERRORS = (McapError, CRCValidationError, struct.error, OSError, EOFError, ValueError,
               KeyError, IndexError, UnicodeDecodeError, OverflowError, MemoryError)


@dataclass(frozen=True)
class Truncation:
    """What a file without a footer still holds: its complete chunks (log times in ns)."""
    file_bytes: int
    readable_bytes: int
    chunks: int
    messages: int
    start_ns: int
    end_ns: int

    @property
    def seconds(self) -> float:
        """s of log time between the first and the last recovered message."""
        return (self.end_ns - self.start_ns) * 1e-9 if self.messages else 0.0

    def describe(self) -> str:
        return (f"truncated (not closed: the recorder was killed or the file was cut): recovered "
                f"{self.messages} messages, {self.seconds:.3f} s, from {self.chunks} complete "
                f"chunks ({self.readable_bytes} of {self.file_bytes} bytes); what followed them is lost")

    def as_dict(self) -> dict:
        return {"messages": self.messages, "seconds": self.seconds, "chunks": self.chunks,
                "readable_bytes": self.readable_bytes, "file_bytes": self.file_bytes}


class _Reader(SeekingReader):
    """A SeekingReader that uses a summary rebuilt by the recovery scan."""

    def __init__(self, stream, summary: Summary) -> None:
        super().__init__(stream, validate_crcs=True, record_size_limit=_RECORD_LIMIT)
        self._rebuilt = summary

    def get_summary(self) -> Summary:
        return self._rebuilt


class McapFile:
    """An open MCAP file: `header`, `summary`, `reader` (an mcap SeekingReader), `truncation`
    (None for a complete file). Raises BagError naming the file and the problem."""

    def __init__(self, path: Path, recover: bool = False) -> None:
        self.path = path
        self._f = open(path, "rb")
        try:
            self._open(recover)
        except BaseException:
            self._f.close()
            raise

    def _open(self, recover: bool) -> None:
        size = os.fstat(self._f.fileno()).st_size
        if size == 0:
            raise self._error("the file is empty (0 bytes)")
        if self._f.read(len(MAGIC)) != MAGIC:
            raise self._error("not an MCAP file (bad magic bytes at the start)")
        self.truncation: Truncation | None = None
        if size >= 2 * len(MAGIC) + _FOOTER_RECORD and self._pread(size - 8, 8) == MAGIC:
            self.summary = self._check_complete(size)
            self._f.seek(0)
            self.reader = SeekingReader(self._f, validate_crcs=True, record_size_limit=_RECORD_LIMIT)
        elif recover:
            self.summary, self.truncation = self._recover(size)
            self._f.seek(0)
            self.reader = _Reader(self._f, self.summary)
        else:
            raise self._error("truncated or not closed cleanly: the MCAP footer is missing at the "
                              "end of the file (recording killed before close, or the file was cut)")
        self.header = self._header()

    def _pread(self, offset: int, length: int) -> bytes:
        return os.pread(self._f.fileno(), length, offset)

    def _error(self, text: str) -> BagError:
        return BagError(f"bag {self.path}: {text}")

    def _header(self) -> Header:
        self._f.seek(0)
        try:
            header = next(iter(StreamReader(self._f, record_size_limit=_RECORD_LIMIT).records))
        except (StopIteration, *READ_ERRORS) as err:
            raise self._error(f"corrupted: no readable MCAP header record ({err})") from None
        if not isinstance(header, Header):
            raise self._error("corrupted: the file does not start with an MCAP header record")
        return header

    def _check_complete(self, size: int) -> Summary:
        """Summary CRC, then one pass over the data section (data-section CRC); the summary."""
        at = size - len(MAGIC) - _FOOTER_RECORD
        op, length, summary_start, summary_offset_start, crc = struct.unpack(
            "<BQQQI", self._pread(at, _FOOTER_RECORD))
        if op != 0x02 or length != 20 or summary_start > at or summary_offset_start > at:
            raise self._error("corrupted: the MCAP footer record is invalid")
        if crc and summary_start:
            covered = self._pread(summary_start, at + _FOOTER_RECORD - 4 - summary_start)
            if zlib.crc32(covered) != crc:
                raise self._error("corrupted: summary section CRC-32 mismatch (index or "
                                  "statistics changed after writing)")
        self._f.seek(0)
        try:
            for record in StreamReader(self._f, validate_crcs=True, emit_chunks=True,
                                       record_size_limit=_RECORD_LIMIT).records:
                if isinstance(record, (DataEnd, Footer)):
                    break
            self._f.seek(0)
            summary = SeekingReader(self._f, record_size_limit=_RECORD_LIMIT).get_summary()
        except CRCValidationError:
            raise self._error("corrupted: data section CRC-32 mismatch (bytes changed after "
                              "writing)") from None
        except READ_ERRORS as err:
            raise self._error(f"corrupted: {type(err).__name__}: {err}") from None
        if summary is None or summary.statistics is None:
            raise self._error("the file has no summary statistics (not written by rosbag2 or "
                              "escher); not supported")
        return summary

    def _recover(self, size: int) -> tuple[Summary, Truncation]:
        """Summary of the complete chunks of a file without a footer, and what it holds."""
        summary, counts = Summary(), defaultdict(int)
        times: list[int] = []
        self._f.seek(0)
        records = iter(StreamReader(self._f, validate_crcs=True, emit_chunks=True,
                                    record_size_limit=_RECORD_LIMIT).records)
        start = end = len(MAGIC)
        while True:
            try:
                record = next(records)
            except StopIteration:
                break
            except READ_ERRORS as err:
                if self._cut_at(end, size):
                    break
                raise self._error(f"corrupted at byte {end}: {type(err).__name__}: {err}") from None
            start, end = end, self._f.tell()
            if isinstance(record, Chunk):
                self._add_chunk(summary, counts, times, record, start, end)
            elif isinstance(record, (Schema, Channel)):
                self._add(summary, record)
            elif isinstance(record, Message):  # unchunked files
                counts[record.channel_id] += 1
                times.append(record.log_time)
            elif isinstance(record, DataEnd):
                break
        messages = sum(counts.values())
        if not messages:
            raise self._error(f"truncated: nothing recoverable: no complete chunk in its {size} "
                              "bytes (the recorder was killed before its first chunk was written)")
        first, last = (min(times), max(times)) if times else (0, 0)
        summary.statistics = Statistics(
            message_count=messages, schema_count=len(summary.schemas),
            channel_count=len(summary.channels), attachment_count=0, metadata_count=0,
            chunk_count=len(summary.chunk_indexes), message_start_time=first,
            message_end_time=last, channel_message_counts=dict(counts))
        return summary, Truncation(size, end, len(summary.chunk_indexes), messages, first, last)

    def _cut_at(self, offset: int, size: int) -> bool:
        """True if the record at offset runs past the end of the file (it was being written)."""
        head = self._pread(offset, 9)
        return len(head) < 9 or offset + 9 + struct.unpack_from("<Q", head, 1)[0] > size

    def _add_chunk(self, summary, counts, times, chunk: Chunk, start: int, end: int) -> None:
        try:
            inner = breakup_chunk(chunk, validate_crc=True)
        except READ_ERRORS as err:
            raise self._error(f"corrupted: chunk at byte {start}: {err}") from None
        stamps = []
        for record in inner:
            if isinstance(record, Message):
                counts[record.channel_id] += 1
                stamps.append(record.log_time)
            else:
                self._add(summary, record)
        if not stamps:
            return
        times += (min(stamps), max(stamps))
        summary.chunk_indexes.append(ChunkIndex(
            message_start_time=chunk.message_start_time, message_end_time=chunk.message_end_time,
            chunk_start_offset=start, chunk_length=end - start, message_index_offsets={},
            message_index_length=0, compression=chunk.compression,
            compressed_size=len(chunk.data), uncompressed_size=chunk.uncompressed_size))

    @staticmethod
    def _add(summary: Summary, record) -> None:
        if isinstance(record, Schema):
            summary.schemas[record.id] = record
        elif isinstance(record, Channel):
            summary.channels[record.id] = record

    def metadata(self) -> list[Metadata]:
        """The file's metadata records (none in a truncated file: they are written at close)."""
        if self.truncation is not None:
            return []
        try:
            return list(self.reader.iter_metadata())
        except READ_ERRORS as err:
            raise self._error(f"corrupted: metadata record: {err}") from None

    def close(self) -> None:
        self._f.close()
