// Translation unit that keeps the patchseg_nn target non-empty until its first layer lands.
