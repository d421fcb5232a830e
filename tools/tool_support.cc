namespace oic {}
