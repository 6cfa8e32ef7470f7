//! Line reading and word splitting, as LAMMPS's `Input::file`, `Input::parse` and
//! `Input::nextword` do it: a trailing `&` joins the next line, an odd number of `"""` keeps
//! reading (newlines kept), `#` starts a comment outside quotes, and words are split on
//! whitespace with `'…'`, `"…"` and `"""…"""` grouping (quotes removed).

use std::io::BufRead;

/// One logical input line.
#[derive(Debug, Clone, PartialEq)]
pub struct RawLine {
    /// 1-based number of its first physical line.
    pub lineno: usize,
    /// Number of physical lines it was read from.
    pub span: usize,
    pub bytes: Vec<u8>,
}

/// Where lines come from: a file can be rewound (`jump SELF`), as lmp rewinds its FILE.
enum Src {
    File(std::io::BufReader<std::fs::File>),
    Other(Box<dyn BufRead>),
}

/// Reads logical lines from any byte source.
pub struct LineReader {
    src: Src,
    /// Physical lines read so far.
    pub physical: usize,
    eof: bool,
}

impl LineReader {
    pub fn new(src: Box<dyn BufRead>) -> Self {
        LineReader {
            src: Src::Other(src),
            physical: 0,
            eof: false,
        }
    }

    pub fn from_file(f: std::fs::File) -> Self {
        LineReader {
            src: Src::File(std::io::BufReader::new(f)),
            physical: 0,
            eof: false,
        }
    }

    /// Back to the first line of a file (false: not a file, or the seek failed).
    pub fn rewind(&mut self) -> bool {
        use std::io::Seek;
        let Src::File(r) = &mut self.src else {
            return false;
        };
        if r.rewind().is_err() {
            return false;
        }
        self.physical = 0;
        self.eof = false;
        true
    }

    /// Next logical line, `None` at end of input. Read errors end the input.
    pub fn next_line(&mut self) -> Option<RawLine> {
        if self.eof {
            return None;
        }
        let mut line: Vec<u8> = Vec::new();
        let mut start = None;
        // whether the line read so far ended in a continuation `&`
        let mut continued = false;
        loop {
            let mut buf = Vec::new();
            let src: &mut dyn BufRead = match &mut self.src {
                Src::File(r) => r,
                Src::Other(r) => r.as_mut(),
            };
            let n = src.read_until(b'\n', &mut buf).unwrap_or(0);
            if n == 0 {
                self.eof = true;
                if continued {
                    // lmp joins nothing at the end of the input: the `&` stays a word
                    line.push(b'&');
                }
                return if start.is_some() {
                    Some(RawLine {
                        lineno: start.unwrap_or(1),
                        span: self.physical + 1 - start.unwrap_or(1),
                        bytes: line,
                    })
                } else {
                    None
                };
            }
            self.physical += 1;
            start.get_or_insert(self.physical);
            let had_newline = buf.last() == Some(&b'\n');
            line.extend_from_slice(&buf);
            if !had_newline {
                // last line without newline: kept as is (LAMMPS does not trim it either,
                // but trailing whitespace never matters after word splitting)
                trim_end(&mut line);
                self.eof = true;
                return Some(RawLine {
                    lineno: start.unwrap_or(1),
                    span: self.physical + 1 - start.unwrap_or(1),
                    bytes: line,
                });
            }
            trim_end(&mut line);
            if line.last() == Some(&b'&') {
                line.pop();
                continued = true;
                continue;
            }
            continued = false;
            if count_triple(&line) % 2 == 1 {
                line.push(b'\n');
                continue;
            }
            return Some(RawLine {
                lineno: start.unwrap_or(1),
                span: self.physical + 1 - start.unwrap_or(1),
                bytes: line,
            });
        }
    }
}

fn trim_end(v: &mut Vec<u8>) {
    while v
        .last()
        .is_some_and(|c| c.is_ascii_whitespace() || *c == 0x0b)
    {
        v.pop();
    }
}

/// Number of `"""` in a line (non-overlapping).
pub fn count_triple(s: &[u8]) -> usize {
    let mut n = 0;
    let mut i = 0;
    while i + 3 <= s.len() {
        if &s[i..i + 3] == b"\"\"\"" {
            n += 1;
            i += 3;
        } else {
            i += 1;
        }
    }
    n
}

/// Strip a `#` comment outside quotes. Errors on unmatched quotes, with LAMMPS's messages.
pub fn strip_comment(s: &str) -> Result<&str, String> {
    comment_start(s.as_bytes()).map(|i| &s[..i])
}

/// Where the comment of a line begins (its length if none), as [`strip_comment`] cuts it.
pub fn comment_start(b: &[u8]) -> Result<usize, String> {
    let find = |from: usize, pat: &[u8]| b[from..].windows(pat.len()).position(|w| w == pat);
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'#' => return Ok(i),
            b'\'' => match find(i + 1, b"'") {
                Some(p) => i = i + 1 + p + 1,
                None => return Err("Unmatched single quote in command".into()),
            },
            b'"' => {
                if b[i..].starts_with(b"\"\"\"") {
                    match find(i + 3, b"\"\"\"") {
                        Some(p) => i = i + 3 + p + 3,
                        None => return Err("Unmatched triple quote in command".into()),
                    }
                } else {
                    match find(i + 1, b"\"") {
                        Some(p) => i = i + 1 + p + 1,
                        None => return Err("Unmatched double quote in command".into()),
                    }
                }
            }
            _ => i += 1,
        }
    }
    Ok(b.len())
}

/// The UTF-8 look-alikes LAMMPS replaces by ASCII (utils::utf8_subst): spaces, quotes, signs.
const LOOKALIKES: &[(&[u8], u8)] = &[
    (b"\xc2\xa0", b' '),     // no-break space
    (b"\xcb\x96", b'+'),     // modifier letter plus sign
    (b"\xcb\x97", b'-'),     // modifier letter minus sign
    (b"\xe2\x80\x80", b' '), // en quad … hair space, zero width space (U+2000–U+200B)
    (b"\xe2\x80\x81", b' '),
    (b"\xe2\x80\x82", b' '),
    (b"\xe2\x80\x83", b' '),
    (b"\xe2\x80\x84", b' '),
    (b"\xe2\x80\x85", b' '),
    (b"\xe2\x80\x86", b' '),
    (b"\xe2\x80\x87", b' '),
    (b"\xe2\x80\x88", b' '),
    (b"\xe2\x80\x89", b' '),
    (b"\xe2\x80\x8a", b' '),
    (b"\xe2\x80\x8b", b' '),
    (b"\xe2\x80\x98", b'\''), // single quotation marks
    (b"\xe2\x80\x99", b'\''),
    (b"\xe2\x80\x9c", b'"'), // double quotation marks
    (b"\xe2\x80\x9d", b'"'),
    (b"\xe2\x80\xaf", b' '), // narrow no-break space
    (b"\xe2\x81\xa0", b' '), // word joiner
    (b"\xe2\x81\xa3", b' '), // invisible separator
    (b"\xe2\x81\xa4", b'+'), // invisible plus
    (b"\xe2\x88\x92", b'-'), // minus sign
    (b"\xef\xbb\xbf", b' '), // zero width no-break space (byte order mark)
];

/// LAMMPS's utils::utf8_subst on a line's bytes: a known look-alike becomes its ASCII
/// character; any other byte that starts a 2-, 3- or 4-byte sequence is dropped (its
/// continuation bytes stay, as do bytes 0xf8–0xff).
pub fn utf8_subst(b: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        let lead = c & 0xe0 == 0xc0 || c & 0xf0 == 0xe0 || c & 0xf8 == 0xf0;
        if !lead {
            out.push(c);
        } else if let Some((seq, a)) = LOOKALIKES.iter().find(|(seq, _)| b[i..].starts_with(seq)) {
            out.push(*a);
            i += seq.len() - 1;
        }
        i += 1;
    }
    out
}

/// A logical line's text as LAMMPS's Input::parse reads it. When the part before the comment
/// holds a non-ASCII byte (LAMMPS: utils::has_utf8), that part is returned substituted
/// ([`utf8_subst`]; bytes that are still not UTF-8 as U+FFFD), to be run without the comment
/// and after the warning. The first value is the line as read, for echo and messages.
pub fn decode_line(bytes: Vec<u8>) -> (String, Option<String>) {
    if bytes.is_ascii() {
        return (String::from_utf8(bytes).unwrap_or_default(), None);
    }
    let cut = match comment_start(&bytes) {
        Ok(c) if !bytes[..c].is_ascii() => {
            Some(String::from_utf8_lossy(&utf8_subst(&bytes[..c])).into_owned())
        }
        // an unmatched quote: the error comes first, as in LAMMPS
        _ => None,
    };
    let text = match String::from_utf8(bytes) {
        Ok(t) => t,
        Err(e) => String::from_utf8_lossy(e.as_bytes()).into_owned(),
    };
    (text, cut)
}

/// One word of a command line.
#[derive(Debug, Clone, PartialEq)]
pub struct Word {
    pub text: String,
    /// Whether it was quoted (quoted words are not keywords to `if`, `run every` …).
    pub quoted: bool,
}

fn is_ws(c: char) -> bool {
    matches!(c, ' ' | '\t' | '\n' | '\x0b' | '\x0c' | '\r')
}

/// Split a (comment-stripped, substituted) line into words.
pub fn split_words(s: &str) -> Result<Vec<Word>, String> {
    let mut words = Vec::new();
    let mut rest = s;
    loop {
        rest = rest.trim_start_matches(is_ws);
        if rest.is_empty() {
            return Ok(words);
        }
        let (text, quoted, after) = if let Some(r) = rest.strip_prefix("\"\"\"") {
            let Some(p) = r.find("\"\"\"") else {
                return Err("Unbalanced quotes in input line".into());
            };
            (&r[..p], true, &r[p + 3..])
        } else if rest.starts_with('"') || rest.starts_with('\'') {
            let q = &rest[..1];
            let r = &rest[1..];
            let Some(p) = r.find(q) else {
                return Err("Unbalanced quotes in input line".into());
            };
            (&r[..p], true, &r[p + 1..])
        } else {
            let p = rest.find(is_ws).unwrap_or(rest.len());
            (&rest[..p], false, &rest[p..])
        };
        if quoted && after.chars().next().is_some_and(|c| !is_ws(c)) {
            return Err("Input line quote not followed by white-space".into());
        }
        words.push(Word {
            text: text.to_string(),
            quoted,
        });
        rest = after;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    fn lines(s: &str) -> Vec<(usize, String)> {
        let mut r = LineReader::new(Box::new(std::io::Cursor::new(s.as_bytes().to_vec())));
        let mut v = Vec::new();
        while let Some(l) = r.next_line() {
            v.push((l.lineno, String::from_utf8(l.bytes).unwrap()));
        }
        v
    }
    #[test]
    fn continuation_and_triple() {
        assert_eq!(
            lines("a 1 &\n   2\nb\n"),
            vec![(1, "a 1    2".into()), (3, "b".into())]
        );
        assert_eq!(
            lines("p \"\"\"x\ny  \n\"\"\" z\nq"),
            vec![(1, "p \"\"\"x\ny\n\"\"\" z".into()), (4, "q".into())]
        );
    }
    #[test]
    fn comments_and_words() {
        assert_eq!(strip_comment("a 'b # c' # d").unwrap(), "a 'b # c' ");
        assert!(strip_comment("a \"b").is_err());
        let w = split_words("print \"a b\" 'c' \"\"\"d \"e\" \"\"\" f").unwrap();
        let t: Vec<_> = w.iter().map(|w| w.text.as_str()).collect();
        assert_eq!(t, vec!["print", "a b", "c", "d \"e\" ", "f"]);
        assert!(split_words("print \"a\"b").is_err());
    }
}
