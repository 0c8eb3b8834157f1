//! The JSON-lines batch input of `fk --batch` and `gsfk --batch` (docs/cli.md): bounded line
//! reading and the streaming, chunk-parallel loop; what a line means is the command's.

use anyhow::{Context, Result};
use rayon::prelude::*;
use std::io::{BufRead, BufReader, BufWriter, Write};

/// Longest accepted batch line in bytes (a problem line is a few hundred bytes). A longer line
/// gets an error line and is skipped without being held in memory, so memory stays bounded
/// whatever the input: at most one chunk of lines of at most this size.
pub const MAX_LINE_BYTES: usize = 1 << 20;

/// One input line of a chunk: its text, or why it cannot be read.
enum BatchItem {
    Text(String),
    Unreadable(String),
}

/// Reads the next line (without its `\n` or `\r\n`) into `buf`, reading at most `max + 1` bytes
/// of it: `Ok(None)` at the end of the input, `Ok(Some(true))` for a line of at most `max` bytes,
/// `Ok(Some(false))` for a longer line, whose rest is then skipped (and `buf` cleared).
pub fn read_bounded_line<R: BufRead>(
    r: &mut R,
    buf: &mut Vec<u8>,
    max: usize,
) -> std::io::Result<Option<bool>> {
    buf.clear();
    let limit = u64::try_from(max).unwrap_or(u64::MAX).saturating_add(1);
    if std::io::Read::take(&mut *r, limit).read_until(b'\n', buf)? == 0 {
        return Ok(None);
    }
    if buf.last() == Some(&b'\n') {
        buf.pop();
        if buf.last() == Some(&b'\r') {
            buf.pop();
        }
        return Ok(Some(true));
    }
    if buf.len() <= max {
        return Ok(Some(true)); // the last line, without a newline
    }
    buf.clear();
    loop {
        let avail = r.fill_buf()?;
        if avail.is_empty() {
            break;
        }
        match avail.iter().position(|&b| b == b'\n') {
            Some(i) => {
                r.consume(i + 1);
                break;
            }
            None => {
                let n = avail.len();
                r.consume(n);
            }
        }
    }
    Ok(Some(false))
}

/// Streams a JSON-lines batch file (`fk --batch`, `gsfk --batch`): reads chunks of `chunk_size`
/// lines (each at most [`MAX_LINE_BYTES`], UTF-8; blank lines skipped), renders each chunk's
/// lines in parallel with `render` (one output line per input line) and writes them in input
/// order. A line that cannot be read gets `{"id": null, "error": "..."}` and the batch goes on;
/// memory stays bounded by one chunk.
pub fn stream_batch(
    path: &str,
    chunk_size: usize,
    render: impl Fn(&str) -> String + Sync,
) -> Result<()> {
    let file =
        std::fs::File::open(path).with_context(|| format!("cannot open batch file {path}"))?;
    let mut reader = BufReader::new(file);
    let mut out = BufWriter::new(std::io::stdout().lock());
    let chunk_size = chunk_size.max(1);
    let mut chunk: Vec<BatchItem> = Vec::with_capacity(chunk_size);
    let mut buf = Vec::new();
    let mut line_no = 0usize;
    loop {
        chunk.clear();
        while chunk.len() < chunk_size {
            let Some(fits) = read_bounded_line(&mut reader, &mut buf, MAX_LINE_BYTES)
                .with_context(|| format!("cannot read batch file {path}"))?
            else {
                break;
            };
            line_no += 1;
            if !fits {
                chunk.push(BatchItem::Unreadable(format!(
                    "line {line_no} is longer than {MAX_LINE_BYTES} bytes"
                )));
                continue;
            }
            match std::str::from_utf8(&buf) {
                Ok(text) if text.trim().is_empty() => {}
                Ok(text) => chunk.push(BatchItem::Text(text.to_owned())),
                Err(_) => chunk.push(BatchItem::Unreadable(format!(
                    "line {line_no} is not valid UTF-8"
                ))),
            }
        }
        if chunk.is_empty() {
            break;
        }
        let rendered: Vec<String> = chunk
            .par_iter()
            .map(|item| match item {
                BatchItem::Text(l) => render(l),
                BatchItem::Unreadable(why) => {
                    serde_json::json!({"id": null, "error": why}).to_string()
                }
            })
            .collect();
        for r in rendered {
            writeln!(out, "{r}")?;
        }
    }
    out.flush()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lines(input: &[u8], max: usize) -> Vec<Option<String>> {
        let mut r = BufReader::with_capacity(4, input);
        let mut buf = Vec::new();
        let mut out = Vec::new();
        while let Some(fits) = read_bounded_line(&mut r, &mut buf, max).unwrap() {
            out.push(fits.then(|| String::from_utf8_lossy(&buf).into_owned()));
        }
        out
    }

    #[test]
    fn bounded_lines() {
        let some = |s: &str| Some(s.to_string());
        assert_eq!(
            lines(b"ab\r\ncdef\n\nxyz", 4),
            vec![some("ab"), some("cdef"), some(""), some("xyz")]
        );
        // A line over the limit is reported once and skipped, whatever its length.
        let mut long = vec![b'x'; 1000];
        long.extend_from_slice(b"\nok\n");
        assert_eq!(lines(&long, 8), vec![None, some("ok")]);
        assert_eq!(lines(&[b'y'; 9], 8), vec![None]);
        assert_eq!(lines(&[b'y'; 8], 8), vec![some("yyyyyyyy")]);
        assert_eq!(lines(b"", 8), Vec::<Option<String>>::new());
    }
}
