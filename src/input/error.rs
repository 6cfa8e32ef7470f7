//! Deck errors: what went wrong, where (file, line, the line text, a caret under the offending
//! word), and a hint. Every error the interpreter reports to a user is a `DeckError`.

use crate::api::CmdError;
use std::fmt;

#[derive(Debug, Clone, PartialEq)]
pub struct DeckError {
    /// Input file name (`-` for stdin, or the name given to `run_string`).
    pub file: String,
    /// 1-based line number of the (first physical line of the) offending input line; 0 if none.
    pub line: u32,
    /// Number of physical lines the input line spans (`&` continuation, triple quotes).
    pub span: u32,
    /// The input line as read (after `&` joining), empty if none.
    pub text: String,
    /// The offending word, if known (the caret goes under its first occurrence in `text`).
    pub word: Option<Box<str>>,
    pub msg: String,
    pub hint: Option<String>,
}

impl DeckError {
    pub fn bare(msg: impl Into<String>) -> Self {
        DeckError {
            file: String::new(),
            line: 0,
            span: 1,
            text: String::new(),
            word: None,
            msg: msg.into(),
            hint: None,
        }
    }
    pub fn from_cmd(e: CmdError, file: &str, line: usize, text: &str) -> Self {
        let line = u32::try_from(line).unwrap_or(u32::MAX);
        DeckError {
            file: file.to_string(),
            line,
            span: 1,
            text: text.to_string(),
            word: e.word.map(String::into_boxed_str),
            msg: e.msg,
            hint: e.hint,
        }
    }
    /// The message with its hint, as one line (what tests match against).
    pub fn message(&self) -> String {
        match &self.hint {
            Some(h) => format!("{}; {h}", self.msg),
            None => self.msg.clone(),
        }
    }
}

impl fmt::Display for DeckError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "ERROR: {}", self.message())?;
        if self.file.is_empty() && self.line == 0 {
            return Ok(());
        }
        if self.span > 1 {
            write!(
                f,
                "\n  --> {}:{}-{}",
                self.file,
                self.line,
                self.line + self.span - 1
            )?;
        } else if self.line == 0 {
            // the file itself (it could not be opened): no line to name
            write!(f, "\n  --> {}", self.file)?;
        } else {
            write!(f, "\n  --> {}:{}", self.file, self.line)?;
        }
        if !self.text.is_empty() {
            // Show the first physical line of a joined/multi-line input line, or all of it.
            let num = self.line.to_string();
            let pad = " ".repeat(num.len());
            for (k, l) in self.text.split('\n').enumerate() {
                let l = clip(l);
                if k == 0 {
                    write!(f, "\n {num} | {l}")?;
                } else {
                    write!(f, "\n {pad} | {l}")?;
                }
            }
            if let Some(w) = self.word.as_deref().filter(|w| !w.is_empty()) {
                let first = self.text.split('\n').next().unwrap_or("");
                if let Some(pos) = find_word(first, w).filter(|p| p + w.len() <= SHOWN) {
                    let col = first[..pos].chars().count();
                    let n = w.chars().count().max(1);
                    write!(f, "\n {pad} | {}{}", " ".repeat(col), "^".repeat(n))?;
                }
            }
        }
        Ok(())
    }
}

impl std::error::Error for DeckError {}

/// Bytes of an input line an error shows (a 10 MB line is not worth echoing).
const SHOWN: usize = 200;

fn clip(l: &str) -> std::borrow::Cow<'_, str> {
    if l.len() <= SHOWN {
        return l.into();
    }
    let mut k = SHOWN;
    while !l.is_char_boundary(k) {
        k -= 1;
    }
    format!("{} ... ({} more bytes)", &l[..k], l.len() - k).into()
}

/// A user's word for a message: at most 40 characters of it.
pub fn shorten(w: &str) -> String {
    if w.chars().count() <= 40 {
        w.to_string()
    } else {
        let head: String = w.chars().take(40).collect();
        format!("{head}... ({} bytes)", w.len())
    }
}

/// Position of `w` in `line`, preferring an occurrence delimited by non-identifier chars.
fn find_word(line: &str, w: &str) -> Option<usize> {
    let is_id = |c: char| c.is_alphanumeric() || c == '_';
    let mut start = 0;
    let mut first = None;
    while let Some(p) = line[start..].find(w) {
        let p = start + p;
        first.get_or_insert(p);
        let before = line[..p].chars().next_back();
        let after = line[p + w.len()..].chars().next();
        if !before.is_some_and(is_id) && !after.is_some_and(is_id) {
            return Some(p);
        }
        start = p + w.len().max(1);
        if start > line.len() {
            break;
        }
    }
    first
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn caret_under_word() {
        let e = DeckError {
            file: "a.in".into(),
            line: 3,
            span: 1,
            text: "pair_stlye sph".into(),
            word: Some("pair_stlye".into()),
            msg: "unknown command 'pair_stlye'".into(),
            hint: Some("did you mean 'pair_style'?".into()),
        };
        let s = e.to_string();
        assert!(s.contains("a.in:3"));
        assert!(s.contains(" 3 | pair_stlye sph\n   | ^^^^^^^^^^"), "{s}");
    }
}
