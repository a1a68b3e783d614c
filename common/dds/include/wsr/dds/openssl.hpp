#pragma once
// Owning pointers for the OpenSSL objects the enclave check (security.cpp) and `wsr security` (the keystore)
// use, and the two PEM readers both need. OpenSSL is Debian's libcrypto, the one Fast DDS's plugins link.

#include <memory>
#include <string>

#include <openssl/bio.h>
#include <openssl/evp.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

namespace wsr::dds::ssl {

template <typename T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using BioPtr = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using CertPtr = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using KeyPtr = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;
using StorePtr = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtxPtr = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;

// OpenSSL's reason for the last failure (and clears its error queue), for an error line.
std::string LastError();

// A read-only memory BIO over 'text' (which must outlive it).
BioPtr MemoryBio(const std::string& text);

// The certificate / unencrypted private key in PEM text; null when it is not one (LastError says why).
CertPtr ReadCertPem(const std::string& pem);
KeyPtr ReadKeyPem(const std::string& pem);

}  // namespace wsr::dds::ssl
