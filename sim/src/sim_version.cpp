// The sim library's sources land here (issue 3).
namespace visatec::sim { int library_version() { return 1; } }
