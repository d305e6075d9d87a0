// libalhazen.so's own translation unit: empty.  The library's code comes
// from the component archives linked whole (cmake/shared.cmake).
