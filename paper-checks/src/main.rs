fn main() {
    println!("no paper check exists yet");
}
