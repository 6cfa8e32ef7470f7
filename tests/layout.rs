//! The layout's rules (docs/architecture.md), measured by scripts/layout-check: no import
//! cycles, at most five upward imports, each explained, and no source file over 800 lines.

#[test]
fn layout_rules_hold() {
    let root = env!("CARGO_MANIFEST_DIR");
    let out = std::process::Command::new("python3")
        .arg(format!("{root}/scripts/layout-check"))
        .output()
        .expect("python3 runs scripts/layout-check");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "layout rules broken:\n{text}");
    assert!(text.contains("0 cycles"), "{text}");
}
