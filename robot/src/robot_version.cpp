// The robot library's sources land here (issue 3).
namespace visatec::robot { int library_version() { return 1; } }
