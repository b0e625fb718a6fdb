# The PKI of DDS Security. security_test: OpenSSL only (making, checking, refusing). 
# security_dds_test: Fast DDS 2.9's plugins with that PKI, in process, labelled "dds".
skein_add_test_executable(security_test
  SOURCES security_test.cpp
  LINK skein_security
  TIMEOUT 60)

skein_add_test_executable(security_dds_test
  SOURCES security_dds_test.cpp
  LINK skein_security skein_transport
  LABEL dds TIMEOUT 90 DISCOVERY_TIMEOUT 60)
