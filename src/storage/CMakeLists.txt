# The SQLite experience store (store.hpp) and its schema and migrations (schema.hpp).
staygo_module(storage SOURCES schema.cpp store.cpp DEPS staygo_policies staygo_core
              LIBS SQLiteCpp SQLite::SQLite3 fmt::fmt)
