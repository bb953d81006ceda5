// LeakSanitizer suppressions for dds_security_tests only.
//
// Why: Debian's libfastrtps 2.9.1 leaks the OpenSSL objects of an identity its PKI-DH plugin
// rejects (the error path of PKIDH::validate_local_identity frees neither the certificate
// chain nor the key it loaded): DdsSecurity.CertificateOfAnotherCaIsRejected creates such a
// participant on purpose, and LeakSanitizer then reports ~20 kB of libcrypto allocations at
// exit (2026-12-15, scripts/test's ASan stage). The stacks end in libcrypto without a Fast DDS
// frame (libcrypto has no frame pointers), so the suppression names the module. Nothing in this
// test binary calls OpenSSL itself; every other leak is still reported.
#if defined(__SANITIZE_ADDRESS__)
extern "C" __attribute__((visibility("default"), used)) const char* __lsan_default_suppressions() {
  return "leak:libcrypto.so\n";
}
#endif
