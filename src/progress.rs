//! Progress bars for long loops: drawn on a terminal (stderr) only, hidden
//! otherwise, so logs and pipes stay clean.

/// A bar of `len` steps labelled `message`; hidden off a terminal.
pub fn bar(len: u64, message: &'static str) -> indicatif::ProgressBar {
    let b = if std::io::IsTerminal::is_terminal(&std::io::stderr()) {
        indicatif::ProgressBar::new(len.max(1))
    } else {
        indicatif::ProgressBar::hidden()
    };
    b.set_message(message);
    b
}
