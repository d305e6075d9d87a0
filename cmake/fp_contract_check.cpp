// Configure-time check of cmake/fp_model.cmake: compiled to assembly, with
// the library's flags this must hold no fused multiply-add instruction.
double alhazen_fp_contract_check(double a, double b, double c) { return a * b + c; }
