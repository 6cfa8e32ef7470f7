//! Property tests: random bytes and near-valid decks and formulas through the tokenizer,
//! substitution, the formula parser and the whole interpreter. Nothing may panic or hang.
//! Jump loops are bounded here (a line budget in the test), not in the product.

use dmp::api::NoEngine;
use dmp::input::variables::Variables;
use dmp::input::{expr, lexer, subst, Interpreter};
use dmp::output::Output;
use proptest::prelude::*;

fn near_valid_formula() -> impl Strategy<Value = String> {
    let atoms = prop::sample::select(vec![
        "1",
        "2.5",
        "1e3",
        ".5",
        "PI",
        "v_a",
        "v_s",
        "v_nope",
        "sqrt(",
        "ln(",
        "ternary(",
        "random(0,1,5)",
        "atan2(",
        "(",
        ")",
        ",",
        "+",
        "-",
        "*",
        "/",
        "%",
        "^",
        "<",
        "<=",
        "==",
        "!=",
        "&&",
        "||",
        "|^",
        "!",
        " ",
        "x[1]",
        "c_foo",
        "f_bar[2]",
        "step",
        "count(all)",
        "sum(v_v)",
        "is_defined(variable,a)",
        "stagger(10,3)",
        "logfreq(1,2,10)",
        "0",
        "=",
        "&",
        "[",
        "]",
        "$",
        "{",
        "}",
    ]);
    prop::collection::vec(atoms, 0..14).prop_map(|v| v.concat())
}

fn near_valid_line() -> impl Strategy<Value = String> {
    let words = prop::sample::select(vec![
        "print",
        "variable",
        "a",
        "b",
        "s",
        "equal",
        "string",
        "index",
        "loop",
        "3",
        "next",
        "jump",
        "SELF",
        "label",
        "L",
        "if",
        "then",
        "elif",
        "else",
        "\"",
        "'",
        "\"\"\"",
        "${a}",
        "$a",
        "$(1+1)",
        "$(v_a:%.3f)",
        "#",
        "&",
        "\n",
        "include",
        "x.inc",
        "log",
        "none",
        "echo",
        "screen",
        "quit",
        "clear",
        "format",
        "%.3f",
        "delete",
        "\"$a > 1\"",
        "\"print hi\"",
        "file",
        "append",
        "universe",
        "yes",
        "internal",
        "1/0",
        "vector",
        "[1,2]",
        "atom",
        "x*2",
        "$",
        "${",
        "$(",
    ]);
    prop::collection::vec(words, 0..10).prop_map(|v| v.join(" "))
}

/// Fuzzed decks may write files (`print … file`, `log`): keep them out of the checkout.
fn in_scratch() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let d = std::env::temp_dir().join(format!("dmp-input-fuzz-{}", std::process::id()));
        std::fs::create_dir_all(&d).expect("scratch");
        std::env::set_current_dir(&d).expect("cd scratch");
    });
}

fn vars() -> Variables {
    let mut v = Variables::new();
    v.set_index("a", vec!["2".into()]);
    v.set_index("s", vec!["abc".into()]);
    v
}

/// Seconds one fuzz case may take: "no hang" is asserted, not assumed.
const CASE_LIMIT: std::time::Duration = std::time::Duration::from_secs(20);

/// Run `f` on a worker thread and fail (naming the input) if it does not finish in time.
fn with_deadline(what: String, f: impl FnOnce() + Send + 'static) {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        f();
        let _ = tx.send(());
    });
    match rx.recv_timeout(CASE_LIMIT) {
        Ok(()) => {}
        Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
            panic!("fuzz case still running after {CASE_LIMIT:?} (a hang): {what}")
        }
        // the worker panicked: re-raise so proptest shrinks the case
        Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => {
            panic!("fuzz case panicked: {what}")
        }
    }
}

/// Run a deck with a budget of input lines so that jump loops end, within CASE_LIMIT.
fn run_bounded(deck: &str) {
    let lines: Vec<&str> = deck.lines().take(40).collect();
    let text = lines.join("\n");
    with_deadline(format!("{text:?}"), move || {
        in_scratch();
        let mut it = Interpreter::new(dmp::engine::new_engine(), Output::silent());
        // jump SELF would re-read the text; stream input refuses SELF, which keeps it bounded
        let _ = it.run_reader("fuzz", std::io::Cursor::new(text.into_bytes()));
        it.finish();
    });
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, .. ProptestConfig::default() })]

    #[test]
    fn formula_parser_never_panics(f in near_valid_formula()) {
        let _ = expr::parse(&f);
        let mut v = vars();
        let _ = v.eval_formula(&f, &mut NoEngine);
        let _ = expr::eval_boolean(&f);
    }

    #[test]
    fn random_text_formulas(f in "\\PC{0,40}") {
        let _ = expr::parse(&f);
        let mut v = vars();
        let _ = v.eval_formula(&f, &mut NoEngine);
        let _ = expr::eval_boolean(&f);
    }

    #[test]
    fn lexer_and_substitution_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..200)) {
        let mut r = lexer::LineReader::new(Box::new(std::io::Cursor::new(bytes)));
        let mut n = 0;
        while let Some(l) = r.next_line() {
            n += 1;
            prop_assert!(n < 1000);
            let s = String::from_utf8_lossy(&l.bytes).into_owned();
            if let Ok(t) = lexer::strip_comment(&s) {
                let mut v = vars();
                let _ = subst::substitute(t, &mut v, &mut NoEngine, &mut |_| {});
                let _ = lexer::split_words(t);
            }
        }
    }

    #[test]
    fn near_valid_lines_substitute_and_split(l in near_valid_line()) {
        let mut v = vars();
        if let Ok(t) = lexer::strip_comment(&l) {
            if let Ok(s) = subst::substitute(t, &mut v, &mut NoEngine, &mut |_| {}) {
                let _ = lexer::split_words(&s);
            }
        }
    }

    #[test]
    fn near_valid_decks_never_panic(lines in prop::collection::vec(near_valid_line(), 0..12)) {
        run_bounded(&lines.join("\n"));
    }

    #[test]
    fn random_byte_decks_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..300)) {
        with_deadline(format!("{bytes:?}"), move || {
            in_scratch();
            let mut it = Interpreter::new(dmp::engine::new_engine(), Output::silent());
            let _ = it.run_reader("bytes", std::io::Cursor::new(bytes));
        });
    }
}

/// A jump loop that runs a bounded number of times through `next` exhaustion terminates.
#[test]
fn bounded_jump_loop_terminates() {
    in_scratch();
    let mut it = Interpreter::new(dmp::engine::new_engine(), Output::silent());
    it.run_string(
        "loop",
        "variable i loop 200\nlabel l\nvariable x equal $i*2\nnext i\njump SELF l\n",
    )
    .expect("loop deck");
    assert!(it.vars.style("i").is_none());
}
