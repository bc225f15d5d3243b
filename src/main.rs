fn main() -> std::process::ExitCode {
    hotmesh::cli::main()
}
