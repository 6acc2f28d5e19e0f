# The SQLite experience store (store.hpp), its rows and checksums (rows.hpp) and its schema and
# migrations (schema.hpp).
staygo_module(storage SOURCES schema.cpp rows.cpp store_settings.cpp store_open.cpp store_audit.cpp
                      store_records.cpp DEPS staygo_policies staygo_core
              LIBS SQLiteCpp SQLite::SQLite3 ZLIB::ZLIB fmt::fmt)
