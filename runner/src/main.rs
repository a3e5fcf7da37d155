fn main() {
    println!("runner: not yet");
}
