domo_add_layer(body
  DEPENDS domo::core)
