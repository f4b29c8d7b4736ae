1 er' #0.led ft:
  , forhe
