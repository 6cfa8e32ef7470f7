fn main() {
    println!("dmp");
}
