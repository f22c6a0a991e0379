fn main() {
    match tipoff::cli::run() {
        Ok(code) => std::process::exit(code),
        Err(err) => {
            eprintln!("error: {}", tipoff::cli::message(&err));
            std::process::exit(2);
        }
    }
}
